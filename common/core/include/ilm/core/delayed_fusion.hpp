#pragma once
// Odometry/pose fusion with delayed measurements (paper, "Filtering"): the PoseEkf predicts on
// odometry and corrects on ILM poses, but an ILM pose is stamped with the exposure time of its
// frame, which is older than the odometry already integrated when the pose arrives. A bounded,
// time-ordered history of events (odometry samples and pose estimates) with the filter state after
// each one lets a late estimate be inserted at its stamp: the filter rolls back to the state
// before it, corrects there, and re-predicts through the later events to now. The result equals
// that of a filter fed every event in stamp order.
//
// Odometry is a zero-order hold, as in FusedLocalizer: a sample stamped t gives the velocity from
// t until the next sample. No allocation after construction.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "ilm/core/pose2.hpp"
#include "ilm/core/pose_ekf.hpp"
#include "ilm/core/pose_fusion.hpp"

namespace ilm {

struct DelayedFusionConfig {
  double buffer_seconds = 2.0;  ///< [s] history kept for replay; older estimates are rejected
  /// Events kept at most (odometry at 100 Hz plus estimates at up to 100 Hz over 2 s fit in 512);
  /// when full, the oldest is dropped and the effective window gets shorter.
  std::size_t capacity = 512;
  double max_speed = 10.0;     ///< [m/s] odometry faster than this on either axis is malformed
  double max_yaw_rate = 20.0;  ///< [rad/s] likewise
  /// [s] an estimate stamped this far after the newest event is malformed (a bogus stamp would
  /// otherwise move the window past all odometry to come).
  double max_estimate_lead = 0.5;
  /// [s] odometry stamped this long after the previous sample is not integrated (one bogus stamp
  /// would move the robot by kilometres): dropped as Jumped.
  double max_odometry_gap = 1.0;
  /// After this many odometry samples in a row that cannot be placed (backwards, too old or
  /// jumped: the source's clock really jumped), the new timeline is taken: the history is dropped
  /// and the current state continues from the next sample, without integrating the jump.
  int rebase_after = 100;
};

class DelayedFusion : public PoseFusion {
 public:
  explicit DelayedFusion(const EkfConfig& ekf_config = {}, const DelayedFusionConfig& config = {});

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
  double time() const override;
  std::size_t buffered() const { return events_.size(); }
  /// Events re-processed by the last add_* call (1 when the event was the newest).
  std::size_t last_replayed() const { return last_replayed_; }

 private:
  struct State {
    bool initialized = false;
    Pose2 pose;
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
    int consecutive_rejections = 0;
    bool have_odometry = false;
    Odometry odometry;  ///< the velocity that holds after this event
  };
  struct Event {
    double t = 0.0;
    bool is_estimate = false;
    bool is_restore = false;  ///< an estimate taken without gating
    Odometry odometry;
    Pose2 z;
    Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
    FusionOutcome outcome = FusionOutcome::Predicted;
    State after;  ///< filter state right after this event
  };

  const State& current() const { return events_.empty() ? base_ : events_.back().after; }
  bool too_far_ahead(double t) const;
  FusionOutcome insert(const Event& event);
  /// Recomputes events_[from..] from the state before `from`.
  void replay(std::size_t from);
  FusionOutcome apply(Event& event, State& state, double t_before);
  void drop_oldest();

  EkfConfig ekf_config_;
  DelayedFusionConfig config_;
  PoseEkf ekf_;
  std::vector<Event> events_;     ///< sorted by t; capacity reserved once
  State base_;                    ///< state before events_.front()
  double base_time_;              ///< [s] time of base_
  double last_odometry_time_;     ///< [s] for the backwards check, survives trimming
  int unplaceable_odometry_ = 0;  ///< odometry samples in a row dropped as backwards, old, jumped
  std::size_t last_replayed_ = 0;
};

}  // namespace ilm
