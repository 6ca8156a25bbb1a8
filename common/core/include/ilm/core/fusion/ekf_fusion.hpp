#pragma once
// Odometry/pose fusion with delayed measurements (paper, "Filtering"): the PoseEkf predicts on
// odometry and corrects on ILM poses, but an ILM pose is stamped with the exposure time of its
// frame, which is older than the odometry already integrated when the pose arrives. A bounded,
// time-ordered history of events (odometry samples and pose estimates) with the filter state after
// each one (FusionHistory) lets a late estimate be inserted at its stamp: the filter rolls back to
// the state before it, corrects there, and re-predicts through the later events to now. The result
// equals that of a filter fed every event in stamp order.
//
// Odometry is a zero-order hold, as PoseFusion says: a sample stamped t gives the velocity from
// t until the next sample. No allocation after construction.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "ilm/core/fusion/fusion_history.hpp"
#include "ilm/core/fusion/pose_ekf.hpp"
#include "ilm/core/fusion/pose_fusion.hpp"
#include "ilm/core/model/pose2.hpp"

namespace ilm {

class EkfFusion : public PoseFusion, private FusionHistory::Filter {
 public:
  explicit EkfFusion(const EkfConfig& ekf_config = {}, const FusionHistoryConfig& config = {});

  /// Odometry measured at time t [s].
  FusionOutcome add_odometry(double t, const Odometry& odometry) override;
  /// A pose measurement of time t [s] with covariance r; may be older than the newest odometry.
  FusionOutcome add_estimate(double t, const Pose2& z, const Eigen::Matrix3d& r) override;
  /// The robot was at `pose` at time t (a previous fusion instance's state): placed in the history
  /// like an estimate, but taken as it is, and the later odometry is replayed from it.
  FusionOutcome restore(double t, const Pose2& pose, const Eigen::Matrix3d& covariance) override;
  /// Forgets the history: the robot is at `pose` at time t.
  void reset(const Pose2& pose, const Eigen::Matrix3d& covariance, double t) override;

  bool initialized() const override { return current().initialized; }
  const Pose2& pose() const override { return current().pose; }
  const Eigen::Matrix3d& covariance() const override { return current().covariance; }
  /// [s] stamp of the newest event (the time pose() refers to); -inf before any event.
  double time() const override { return history_.newest_stamp(); }
  std::size_t buffered() const { return history_.size(); }
  /// Events re-processed by the last add_* call (1 when the event was the newest).
  std::size_t last_replayed() const { return history_.last_replayed(); }

 private:
  /// The filter state after an event, one per history slot.
  struct State {
    bool initialized = false;
    Pose2 pose;
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
    int consecutive_rejections = 0;
  };

  const State& current() const { return states_[history_.newest_slot()]; }
  // FusionHistory::Filter
  FusionOutcome step(const FusionEvent& event, const Odometry* velocity, double held_until, double t_before,
                     std::size_t before, std::size_t after) override;
  /// The EKF state carries no time: only the covariance grows for the unknown motion.
  void rebased(std::size_t slot, double t, double unknown_seconds) override;
  /// The correction of `state` (predicted to the estimate's stamp) by an estimate or a restore.
  FusionOutcome correct(const FusionEvent& event, State& state);

  EkfConfig ekf_config_;
  FusionHistoryConfig config_;
  PoseEkf ekf_;
  FusionHistory history_;
  std::vector<State> states_;  ///< by history slot
};

}  // namespace ilm
