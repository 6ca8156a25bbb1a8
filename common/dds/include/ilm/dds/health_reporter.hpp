#pragma once
// A process's `health` writer and the counters it reports: what the process took in, sent and
// dropped since it started (the monitor turns them into rates, and a restart is seen as counters
// that start again). Counting is lock-free: the DDS callbacks of several readers count at once.

#include <atomic>
#include <chrono>
#include <string>

#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/health.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm::dds {

class HealthReporter {
 public:
  HealthReporter(Participant& participant, std::string process, std::string robot_id);

  void count_received() { ++received_; }
  void count_published() { ++published_; }
  void count_dropped() { ++dropped_; }
  /// Counts a write's outcome: published when `written`, else dropped.
  void count_write(bool written) { written ? ++published_ : ++dropped_; }

  unsigned long long received() const { return received_; }
  unsigned long long published() const { return published_; }
  unsigned long long dropped() const { return dropped_; }

  /// Publishes `health` with these counters, adding `more_dropped` (drops another part of the
  /// process counts itself, as a filter's totals) to the dropped ones.
  void publish(msg::HealthState state, const std::string& detail, unsigned long long more_dropped = 0);
  /// Waits up to `timeout` until a health reader is matched and every matched one has the last
  /// sample, so that it survives the process's exit.
  void flush(std::chrono::milliseconds timeout);

 private:
  std::string process_, robot_id_;
  std::atomic<unsigned long long> received_{0}, published_{0}, dropped_{0};
  Writer<msg::Health, msg::HealthPubSubType> writer_;
};

}  // namespace ilm::dds
