#pragma once
// ilm-fusion's `team/pose`: the robot's current fused state, published for its
// teammates at a fixed rate (default 10 Hz) by a thread of its own, so that the 100 Hz odometry
// path never waits for it (it only takes the fusion mutex for a copy, `rate` times a second).

#include <Eigen/Core>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ilm/core/model/pose2.hpp"
#include "ilm/dds/team.hpp"

namespace ilm {

/// What fusion shares: the state it publishes on fused_state.
struct TeamPoseState {
  double stamp = 0.0;  ///< [s] the fused state's stamp (its newest odometry)
  Pose2 pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  bool localized = false;
  std::string active_solver;  ///< solver of the last applied estimate
};

class TeamSharing {
 public:
  /// Publishes `state()` every 1/rate_hz s in the partition of `team` as `robot_id`; nothing
  /// while `state()` is nullopt (no odometry yet). rate_hz > 0.
  TeamSharing(dds::Participant& participant, const std::string& team, const std::string& robot_id,
              double rate_hz, std::function<std::optional<TeamPoseState>()> state);
  ~TeamSharing();  ///< stops the thread, then deletes the writer
  TeamSharing(const TeamSharing&) = delete;
  TeamSharing& operator=(const TeamSharing&) = delete;

  unsigned long long published() const;
  /// The robot's own view of its team: every teammate's newest pose and its age (health detail).
  std::vector<Teammate> teammates();

 private:
  void run();

  dds::TeamPosePublisher publisher_;
  /// Teammates' poses as this robot holds them (what a behaviour process on it would read); their
  /// count and oldest age go out in every team/pose, so the bench sees each robot's view.
  dds::TeammatePoses view_;
  std::chrono::nanoseconds period_;
  std::function<std::optional<TeamPoseState>()> state_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  unsigned long long published_ = 0;
  std::thread thread_;  // last: starts once everything above exists
};

}  // namespace ilm
