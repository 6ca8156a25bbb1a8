#pragma once
// How long a fuzz test runs, and with which seed. A short seeded run by default (what ctest runs in
// both presets); a long run by environment, for example
//   ILM_FUZZ_SECONDS=600 ILM_FUZZ_ITERATIONS=100000000 build/debug/tests/fuzz/test_fuzz_log
// ILM_FUZZ_SEED replays a run: every case derives its generator from it and prints it, so that a
// failure seen once is seen again with the same seed and iteration count.

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>

namespace ilm::fuzz {

inline unsigned long long env_number(const char* name, unsigned long long fallback) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return fallback;
  return std::strtoull(text, nullptr, 10);
}

/// Runs up to `iterations` rounds or `seconds` of wall time, whichever ends first.
class Budget {
 public:
  /// `name` picks the case's own stream of the seed; the defaults are the short run's.
  Budget(std::string name, unsigned long long iterations, double seconds)
      : name_(std::move(name)),
        seed_(static_cast<std::uint32_t>(env_number("ILM_FUZZ_SEED", 20240611))),
        iterations_(env_number("ILM_FUZZ_ITERATIONS", iterations)),
        seconds_(static_cast<double>(env_number("ILM_FUZZ_SECONDS", 0))),
        start_(std::chrono::steady_clock::now()) {
    if (seconds_ <= 0.0) seconds_ = seconds;
    // The case's name mixed into the seed: two cases never replay the same stream.
    std::seed_seq sequence(name_.begin(), name_.end());
    std::uint32_t mix = 0;
    sequence.generate(&mix, &mix + 1);
    rng_.seed(seed_ ^ mix);
    std::cout << "[fuzz] " << name_ << ": seed " << seed_ << " (ILM_FUZZ_SEED), up to " << iterations_
              << " iterations (ILM_FUZZ_ITERATIONS) or " << seconds_ << " s (ILM_FUZZ_SECONDS)" << std::endl;
  }

  /// True while another round may run; counts the rounds.
  bool next() {
    if (done_ >= iterations_ || elapsed() >= seconds_) return false;
    ++done_;
    return true;
  }
  std::mt19937& rng() { return rng_; }
  unsigned long long done() const { return done_; }
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  std::uint32_t seed() const { return seed_; }
  /// "1234 iterations in 2.1 s": for the summary line every case prints.
  void report(const std::string& figures) const {
    std::cout << "[fuzz] " << name_ << ": seed " << seed_ << ", " << done_ << " iterations in " << elapsed()
              << " s; " << figures << std::endl;
  }

 private:
  std::string name_;
  std::uint32_t seed_;
  unsigned long long iterations_;
  double seconds_;
  std::chrono::steady_clock::time_point start_;
  std::mt19937 rng_;
  unsigned long long done_ = 0;
};

}  // namespace ilm::fuzz
