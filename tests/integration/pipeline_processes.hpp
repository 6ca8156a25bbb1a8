#pragma once
// The simulated pipeline's processes started one by one (not through ilm-launch), so that a test
// can choose their order, kill one and start it again; and an observer that collects what a test
// asserts on: ground truth, fused states, pose estimates and every process's health.

#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "ilm/core/accuracy.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm::test {

inline std::string source_path(const std::string& relative) {
  return std::string(ILM_SOURCE_DIR) + "/" + relative;
}

/// Command lines of the sim deployment's processes (config/deploy/sim.yaml) on `domain`.
inline std::vector<std::string> pipeline_command(const std::string& name, int domain,
                                                 const std::string& fusion_state_file = "") {
  const std::string d = std::to_string(domain);
  if (name == "ilm-sim")
    return {service_binary(name), "--config", source_path("config/services/sim.yaml"), "--domain", d};
  if (name == "ilm-perception")
    return {service_binary(name), "--config", source_path("config/services/perception.yaml"), "--domain", d};
  if (name == "ilm-solver")
    return {service_binary(name),
            "--config",
            source_path("config/localizer/ilm.yaml"),
            "--field",
            source_path("config/field/adult_size.yaml"),
            "--domain",
            d};
  if (name == "ilm-fusion")
    return {service_binary(name), "--config",       source_path("config/localizer/ilm.yaml"), "--domain", d,
            "--state-file",       fusion_state_file};
  throw std::invalid_argument("not a pipeline process: " + name);
}

/// A robot of the simulated team of config/deploy/sim_team.yaml on `domain`: its own --robot-id
/// and process names, fusion sharing in team1, and robot1..3 walking the rectangle, C and X with
/// their own seeds and starts.
inline std::vector<std::string> team_robot_command(const std::string& service, const std::string& robot,
                                                   int domain) {
  std::vector<std::string> argv = pipeline_command(service, domain, /*fusion_state_file=*/"");
  argv.insert(argv.end(), {"--robot-id", robot, "--process-name", service + "-" + robot});
  if (service == "ilm-fusion") argv.insert(argv.end(), {"--team", "team1"});
  if (service == "ilm-sim") {
    const int k = static_cast<int>(robot.back() - '0');
    const char* shapes[] = {"rectangle", "c", "x"};
    argv.insert(argv.end(), {"--shape", shapes[k - 1], "--seed", std::to_string(k), "--start-x-fraction",
                             k == 3 ? "0.7" : "0.5"});
  }
  return argv;
}

inline std::int64_t stamp_ms(const msg::TimeStamp& stamp) {
  return std::llround(dds::to_seconds(stamp) * 1000.0);
}

/// Everything a robustness test looks at, collected on Fast DDS threads under one mutex.
class PipelineObserver {
 public:
  struct Fused {
    std::int64_t stamp_ms;
    Pose2 pose;
    bool localized;
    double arrival;  ///< [s] system clock
  };
  struct HealthSeen {
    msg::HealthState state;
    std::string detail;
    unsigned long long received, published, dropped;
  };

  explicit PipelineObserver(dds::Participant& participant)
      : truth_(participant, "sim/ground_truth",
               [this](const msg::GroundTruth& g, const dds::fdds::SampleInfo&) {
                 std::lock_guard<std::mutex> lock(mutex_);
                 truth_by_ms_[stamp_ms(g.stamp())] = dds::from_msg(g.pose());
               }),
        fused_(participant, "fused_state",
               [this](const msg::FusedState& f, const dds::fdds::SampleInfo&) {
                 std::lock_guard<std::mutex> lock(mutex_);
                 fused_states_.push_back(
                     {stamp_ms(f.stamp()), dds::from_msg(f.pose()), f.localized(), dds::now_seconds()});
               }),
        estimates_(participant, "pose_estimate",
                   [this](const msg::PoseEstimate&, const dds::fdds::SampleInfo&) {
                     std::lock_guard<std::mutex> lock(mutex_);
                     ++estimates_seen_;
                   }),
        health_(participant, "health", [this](const msg::Health& h, const dds::fdds::SampleInfo&) {
          std::lock_guard<std::mutex> lock(mutex_);
          health_by_process_[std::string(h.process())] =
              HealthSeen{h.state(), std::string(h.detail()), h.received(), h.published(), h.dropped()};
        }) {}

  std::vector<Fused> fused() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return fused_states_;
  }
  unsigned long long estimates() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return estimates_seen_;
  }
  std::map<std::string, HealthSeen> health() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return health_by_process_;
  }
  /// Localized fused states (from index `first` on) against the ground truth at the same stamp.
  AccuracyStats accuracy(std::size_t first = 0) const {
    std::lock_guard<std::mutex> lock(mutex_);
    AccuracyStats stats;
    for (std::size_t k = first; k < fused_states_.size(); ++k) {
      const Fused& f = fused_states_[k];
      const auto it = truth_by_ms_.find(f.stamp_ms);
      if (f.localized && it != truth_by_ms_.end()) stats.add(f.pose, it->second);
    }
    return stats;
  }
  bool localized() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return !fused_states_.empty() && fused_states_.back().localized;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::int64_t, Pose2> truth_by_ms_;
  std::vector<Fused> fused_states_;
  unsigned long long estimates_seen_ = 0;
  std::map<std::string, HealthSeen> health_by_process_;
  // Readers last: destroyed first, so no callback runs into destroyed members.
  dds::Reader<msg::GroundTruth, msg::GroundTruthPubSubType> truth_;
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused_;
  dds::Reader<msg::PoseEstimate, msg::PoseEstimatePubSubType> estimates_;
  dds::Reader<msg::Health, msg::HealthPubSubType> health_;
};

}  // namespace ilm::test
