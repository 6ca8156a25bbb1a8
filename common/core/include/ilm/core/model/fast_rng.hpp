#pragma once
// A small, portable random generator whose whole state is a value (48 bytes): xoshiro256** (Blackman
// and Vigna, "Scrambled linear pseudorandom number generators", 2021) seeded with splitmix64, and
// polar-method normals. ParticleFusion keeps one in every history entry, so that replaying events
// after a late estimate draws the same numbers a filter fed in stamp order draws; std::mt19937 (2.5
// kB) and std::normal_distribution (implementation-defined output) suit that less well.

#include <cmath>
#include <cstdint>

namespace ilm {

class FastRng {
 public:
  FastRng() : FastRng(1) {}
  explicit FastRng(std::uint64_t seed) {
    for (std::uint64_t& word : s_) {  // splitmix64
      seed += 0x9e3779b97f4a7c15ULL;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      word = z ^ (z >> 31);
    }
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  /// Standard normal (Marsaglia's polar method: no trigonometry; the second value of each pair is
  /// kept for the next call).
  double normal() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    double u = 0.0, v = 0.0, s = 0.0;
    do {
      u = 2.0 * uniform01() - 1.0;
      v = 2.0 * uniform01() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double m = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * m;
    have_spare_ = true;
    return u * m;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  std::uint64_t s_[4] = {};
  double spare_ = 0.0;
  bool have_spare_ = false;
};

}  // namespace ilm
