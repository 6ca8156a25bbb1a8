#pragma once
// Which services are up, as a test sees them: every service publishes its health (keyed by its
// process name) once a second from its start, so a health sample of a process means that the
// process runs and has discovered the test's participant. Tests wait on it instead of a fixed
// start-up allowance.

#include <chrono>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "ilm/dds/endpoints.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "wait_until.hpp"

namespace ilm::test {

class HealthWatch {
 public:
  explicit HealthWatch(dds::Participant& participant)
      : reader_(participant, "health", [this](const msg::Health& h, const dds::fdds::SampleInfo&) {
          std::lock_guard<std::mutex> lock(mutex_);
          seen_.insert(std::string(h.process()));
        }) {}

  /// True once `process` (its health.process name) has published its health.
  bool seen(const std::string& process) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return seen_.count(process) > 0;
  }
  /// Waits until each of `processes` is up.
  bool wait_for(const std::vector<std::string>& processes, std::chrono::milliseconds timeout) const {
    return wait_until(
        [&] {
          for (const std::string& process : processes)
            if (!seen(process)) return false;
          return true;
        },
        timeout);
  }

 private:
  mutable std::mutex mutex_;
  std::set<std::string> seen_;
  dds::Reader<msg::Health, msg::HealthPubSubType> reader_;
};

}  // namespace ilm::test
