#pragma once
// ilm-amcl's algorithm behind the shared solver node (solver-common/solver_node.hpp, which owns
// the topics ilm-solver has too, so that the rest of the system cannot tell which solver runs):
// the core's augmented MCL (Probabilistic Robotics Table 8.3, the paper's aMCL baseline), plus
// `odometry` for the particles' motion update, and the latest usable `fused_state` to restart
// from. On `control`: CONTROL_SET_POSE puts the cloud around the pose, CONTROL_RELOCALIZE spreads
// it over the whole field.
//
// Odometry arrives ahead of the frames (a frame is stamped with its exposure time and reaches the
// solver tens of milliseconds later), so it is queued and integrated up to each frame's stamp
// before the frame is weighed: the particles are where the robot was when the camera saw it.

#include <atomic>
#include <deque>
#include <mutex>
#include <string>
#include <utility>

#include "ilm/core/amcl/amcl.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "solver_algorithm.hpp"

namespace ilm {

class AmclSolverAlgorithm final : public SolverAlgorithm {
 public:
  /// Reads `odometry` of `robot_id` from `participant` from now on.
  AmclSolverAlgorithm(dds::Participant& participant, const FieldMap& map, const AmclConfig& amcl_config,
                      std::string robot_id);

  SolverAnswer solve(const SolverFrame& frame, const dds::FusedPrior* prior) override;
  void set_pose(const Pose2& T_world_body, double last_frame_stamp) override;
  void relocalize() override;
  /// No (as before the node was shared): the node's pause after a command already keeps it from
  /// restarting the cloud, and afterwards it is handed on only while it is current.
  bool forgets_prior_on_command() const override { return false; }
  unsigned long long dropped_inputs() const override { return dropped_odometry_; }

 private:
  void on_odometry(const msg::Odometry& sample);
  /// Integrates the queued odometry stamped up to t [s]. With mutex_ held.
  void integrate_odometry_until(double t);
  /// Restarts the cloud around `prior` when the filter has not converged. With mutex_ held.
  void maybe_start_from(const dds::FusedPrior* prior);

  /// [s] odometry this much older than the newest sample is integrated without waiting for a
  /// frame (frames stopped: the cloud keeps moving with the robot).
  static constexpr double kMaxOdometryWait = 0.5;
  /// Frames in a row without an ok estimate after which a fused state may restart the cloud. A
  /// backup started mid-run (or restarted) thus starts where fusion knows the robot is, instead of
  /// converging from the rules' start distribution on the touch lines.
  static constexpr int kRestartAfterFrames = 10;
  /// Floors of the estimate's covariance ([m], [rad] sigma): the cloud's spread after resampling
  /// can be a few centimetres, which fusion would take as near-certain.
  static constexpr double kMinSigma = 0.1, kMinHeadingSigma = 0.05;
  /// Odometry faster than this is malformed ([m/s], [rad/s]; as ilm-fusion's checks).
  static constexpr double kMaxSpeed = 10.0, kMaxYawRate = 20.0;

  std::string robot_id_;
  // Guards everything below up to the counter: frames (the node, under its own lock) and odometry
  // arrive on different listener threads.
  std::mutex mutex_;
  Amcl amcl_;
  std::deque<std::pair<double, Odometry>> odometry_;  ///< (stamp [s], velocities), not integrated yet
  double last_odometry_time_ = -1.0;                  ///< [s]
  int not_ok_in_a_row_ = kRestartAfterFrames;         ///< frames without an ok estimate
  std::atomic<unsigned long long> dropped_odometry_{0};
  // Last: destroyed first, so no callback runs into a half-destroyed algorithm.
  dds::Reader<msg::Odometry, msg::OdometryPubSubType> odometry_reader_;
};

}  // namespace ilm
