#pragma once
// One service process under fuzz: started as a child on its own domain, a test participant beside
// it on loopback (config/dds/loopback.xml), and that process's `health` as it reports it. The
// fuzz tests judge a run by the counters the service itself publishes.

#include <stdlib.h>

#include <chrono>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm::fuzz {

using namespace std::chrono_literals;

struct Counters {
  unsigned long long received = 0, published = 0, dropped = 0;
  double stamp = 0.0;  ///< [s] of the health sample
  std::string detail;
};

/// The children inherit the environment: under AddressSanitizer they skip the check that a
/// mismatch inside Fast DDS 2.9.1 trips when a DataReader is deleted (test_fuzz_handlers.cpp),
/// unless ASAN_OPTIONS says otherwise. Without the sanitizer the variable is not read.
inline void allow_fast_dds_delete_mismatch() {
  setenv("ASAN_OPTIONS", "new_delete_type_mismatch=0", /*overwrite=*/0);
}

class ServiceUnderFuzz {
 public:
  ServiceUnderFuzz(const std::vector<std::string>& argv, int domain, std::string process)
      : process_name_(std::move(process)),
        child_((allow_fast_dds_delete_mismatch(), argv)),
        participant_(domain, dds::default_profiles_path(), "test_fuzz_" + process_name_),
        health_(participant_, "health", [this](const msg::Health& h, const dds::fdds::SampleInfo&) {
          if (h.process() != process_name_) return;
          std::lock_guard<std::mutex> lock(mutex_);
          latest_ = Counters{h.received(), h.published(), h.dropped(), dds::to_seconds(h.stamp()),
                             h.detail().to_string()};
        }) {}

  dds::Participant& participant() { return participant_; }
  test::ChildProcess& child() { return child_; }

  std::optional<Counters> latest() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
  }
  /// The first health sample stamped after `after` [s] plus a margin for the samples still in
  /// flight and in the service's listener queues; nullopt if none comes within `timeout`.
  std::optional<Counters> health_after(double after, std::chrono::milliseconds timeout = 6s) const {
    std::optional<Counters> seen;
    test::wait_until(
        [&] {
          seen = latest();
          return seen && seen->stamp > after + 0.3;
        },
        timeout);
    if (seen && seen->stamp > after + 0.3) return seen;
    return std::nullopt;
  }

 private:
  std::string process_name_;
  test::ChildProcess child_;
  dds::Participant participant_;
  mutable std::mutex mutex_;
  std::optional<Counters> latest_;
  dds::Reader<msg::Health, msg::HealthPubSubType> health_;  // last: destroyed first
};

/// What a fuzz phase sent to the service's robot, for the bounds on what it must have dropped.
struct Sent {
  unsigned long long own = 0;      ///< samples of the service's robot, written
  unsigned long long invalid = 0;  ///< of those, ones the service must reject
  unsigned long long other = 0;    ///< other robots' samples: neither received nor dropped
  unsigned long long refused = 0;  ///< not written at all (the writer refuses, e.g. over the IDL bound)
};

/// The service's counters over a phase are consistent with what was sent: every reject it got is
/// counted, and another robot's sample is not taken in. Loss on the way (best-effort topics, a
/// keep-last reader overtaken) can only hide rejects, at most the samples that never arrived.
inline std::string check_counts(const Counters& before, const Counters& after, const Sent& sent,
                                bool dropped_at_most_received = true) {
  const unsigned long long received = after.received - before.received,
                           dropped = after.dropped - before.dropped;
  const unsigned long long lost = sent.own > received ? sent.own - received : 0;
  const unsigned long long must_drop = sent.invalid > lost ? sent.invalid - lost : 0;
  std::string problems;
  if (received > sent.own)
    problems += "received " + std::to_string(received) + " > " + std::to_string(sent.own) +
                " sent for its robot (another robot's samples taken in?); ";
  if (dropped < must_drop)
    problems += "dropped " + std::to_string(dropped) + " < " + std::to_string(must_drop) +
                " invalid samples that arrived; ";
  if (dropped_at_most_received && dropped > received)
    problems += "dropped " + std::to_string(dropped) + " > received " + std::to_string(received) + "; ";
  return problems;
}

inline std::string describe(const Sent& s, const Counters& before, const Counters& after) {
  return std::to_string(s.own) + " own samples (" + std::to_string(s.invalid) + " invalid), " +
         std::to_string(s.other) + " of other robots, " + std::to_string(s.refused) +
         " refused by the writer; " + "service received " + std::to_string(after.received - before.received) +
         ", dropped " + std::to_string(after.dropped - before.dropped);
}

}  // namespace ilm::fuzz
