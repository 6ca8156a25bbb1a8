#pragma once
// What a fault test looks at, over time: the fused position error per fused state (against the
// ground truth of the same stamp) with its arrival time, and every health sample of every process
// with its arrival time, so that a test can ask "how large was the error during the fault", "when
// was it back within 0.3 m for good" and "what did fusion's health say meanwhile".

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm::test {

class FaultObserver {
 public:
  struct Error {
    double arrival;  ///< [s] system clock
    double error;    ///< [m] fused position vs truth at its stamp
  };
  struct HealthSeen {
    double arrival;  ///< [s] system clock
    std::string process;
    msg::HealthState state;
    std::string detail;
  };

  explicit FaultObserver(dds::Participant& participant)
      : truth_(participant, "sim/ground_truth",
               [this](const msg::GroundTruth& g, const dds::fdds::SampleInfo&) {
                 std::lock_guard<std::mutex> lock(mutex_);
                 truth_by_ms_[ms(g.stamp())] = dds::from_msg(g.pose());
                 // The truth of a stamp comes before the fused state of that stamp (fusion waits
                 // for the odometry, written after it); keep 10 s of it.
                 while (!truth_by_ms_.empty() && truth_by_ms_.begin()->first < ms(g.stamp()) - 10000)
                   truth_by_ms_.erase(truth_by_ms_.begin());
               }),
        fused_(participant, "fused_state",
               [this](const msg::FusedState& f, const dds::fdds::SampleInfo&) {
                 std::lock_guard<std::mutex> lock(mutex_);
                 fused_arrivals_.push_back({dds::now_seconds(), f.localized()});
                 if (!f.localized()) return;
                 const auto it = truth_by_ms_.find(ms(f.stamp()));
                 if (it == truth_by_ms_.end()) return;
                 const Pose2 p = dds::from_msg(f.pose());
                 errors_.push_back({dds::now_seconds(), std::hypot(p.x - it->second.x, p.y - it->second.y)});
               }),
        health_(participant, "health", [this](const msg::Health& h, const dds::fdds::SampleInfo&) {
          std::lock_guard<std::mutex> lock(mutex_);
          health_seen_.push_back(
              {dds::now_seconds(), std::string(h.process()), h.state(), std::string(h.detail())});
        }) {}

  std::vector<Error> errors() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return errors_;
  }
  /// Fused states that arrived in [from, to), localized or not, and how many of them were
  /// localized: tells "fusion published nothing to us" from "fusion lost its fix" on a failure.
  std::pair<std::size_t, std::size_t> fused_between(double from, double to) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::pair<std::size_t, std::size_t> counts{0, 0};
    for (const FusedArrival& f : fused_arrivals_)
      if (f.arrival >= from && f.arrival < to) {
        ++counts.first;
        if (f.localized) ++counts.second;
      }
    return counts;
  }
  /// fused_state writers matched now (discovery: 0 when fusion's writer was lost and not found again).
  int fused_writers_matched() const { return fused_.matched(); }
  std::vector<HealthSeen> health() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return health_seen_;
  }
  /// Matched fused states that arrived in [from, to).
  std::vector<Error> errors_between(double from, double to) const {
    std::vector<Error> out;
    for (const Error& e : errors())
      if (e.arrival >= from && e.arrival < to) out.push_back(e);
    return out;
  }
  static double max_error(const std::vector<Error>& errors) {
    double m = 0.0;
    for (const Error& e : errors) m = std::max(m, e.error);
    return m;
  }
  /// [s] from `from` to the arrival of the first state after which every state up to `to` is
  /// within `bound`; negative when the last one is not.
  double back_within(double bound, double from, double to) const {
    const std::vector<Error> window = errors_between(from, to);
    if (window.empty() || window.back().error > bound) return -1.0;
    double since = from;
    for (const Error& e : window)
      if (e.error > bound) since = e.arrival;
    return since - from;
  }

 private:
  static std::int64_t ms(const msg::TimeStamp& stamp) {
    return std::llround(dds::to_seconds(stamp) * 1000.0);
  }

  mutable std::mutex mutex_;
  std::map<std::int64_t, Pose2> truth_by_ms_;
  struct FusedArrival {
    double arrival;  ///< [s] system clock
    bool localized;
  };
  std::vector<Error> errors_;
  std::vector<FusedArrival> fused_arrivals_;
  std::vector<HealthSeen> health_seen_;
  // Readers last: destroyed first, so no callback runs into destroyed members.
  dds::Reader<msg::GroundTruth, msg::GroundTruthPubSubType> truth_;
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused_;
  dds::Reader<msg::Health, msg::HealthPubSubType> health_;
};

}  // namespace ilm::test
