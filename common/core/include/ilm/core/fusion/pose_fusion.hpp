#pragma once
// The fusion of odometry with pose estimates (paper, "Filtering") behind one interface, so that a
// process can take the EKF (EkfFusion) or the particle filter (ParticleFusion; the paper's team
// used a particle filter at RoboCup 2024) from its configuration. Both keep a history: they take
// estimates stamped with their frame's exposure time, older than the newest odometry, and place
// them at that stamp. FusedLocalizer runs either of them, or the EKF fed in stamp order without a
// history (InOrderEkfFusion, for logs).
//
// Odometry is a zero-order hold: a sample stamped t gives the velocity from t until the next one,
// for at most FusionHistoryConfig::odometry_timeout (InOrderEkfFusion: until the next one). For the
// time beyond that which passes without odometry (a stalled walking engine or state estimator),
// judged by the stamps of the state and the next sample or estimate, the robot's motion is unknown
// but bounded: the pose stays where it is and its covariance grows by (gap_max_speed t)^2 per axis
// and (gap_max_turn_rate t)^2 in heading (at most pi^2), so that the next correct estimate passes
// the gate. Odometry dropped before a rebase onto a new timeline grows it likewise.
// Implementations return an outcome for every input (no exceptions) and allocate nothing per call.

#include <Eigen/Core>

#include "ilm/core/fusion/pose_ekf.hpp"
#include "ilm/core/model/pose2.hpp"

namespace ilm {

enum class FusionOutcome {
  Predicted,  ///< odometry integrated
  Applied,    ///< estimate fused (Mahalanobis gate passed)
  Gated,      ///< estimate implausible for the filter: ignored
  Reset,      ///< estimate (re)initialized the filter: the first one, or after repeated gating
  TooOld,     ///< older than the history: cannot be placed, dropped
  Backwards,  ///< odometry stamped before the previous odometry sample: dropped
  Jumped,     ///< odometry stamped more than max_odometry_gap after the previous one: dropped
  Invalid,    ///< NaN/inf, velocities out of range, covariance not positive definite: dropped
};

class PoseFusion {
 public:
  virtual ~PoseFusion() = default;

  /// Odometry measured at time t [s].
  virtual FusionOutcome add_odometry(double t, const Odometry& odometry) = 0;
  /// A pose measurement of time t [s] with covariance r; may be older than the newest odometry.
  virtual FusionOutcome add_estimate(double t, const Pose2& z, const Eigen::Matrix3d& r) = 0;
  /// The robot was at `pose` at time t (a previous fusion instance's state): placed in the history
  /// like an estimate, but taken as it is, and the later odometry is replayed from it.
  virtual FusionOutcome restore(double t, const Pose2& pose, const Eigen::Matrix3d& covariance) = 0;
  /// Forgets the history: the robot is at `pose` at time t.
  virtual void reset(const Pose2& pose, const Eigen::Matrix3d& covariance, double t) = 0;
  /// A frame stamped t is about to be localized from pose(). A filter fed in stamp order
  /// (InOrderEkfFusion) predicts its state to t, so that the frame's guess is the pose at its
  /// exposure; a filter with a history (EkfFusion, ParticleFusion) keeps the state of its newest
  /// event and places the frame's estimate at t when it comes.
  virtual void advance_to(double /*t*/) {}

  virtual bool initialized() const = 0;
  /// T_world_body at time(); meaningful once initialized().
  virtual const Pose2& pose() const = 0;
  /// Of (x [m], y [m], theta [rad]) at time().
  virtual const Eigen::Matrix3d& covariance() const = 0;
  /// [s] stamp of the newest event (the time pose() refers to); -inf before any event.
  virtual double time() const = 0;

 protected:
  PoseFusion() = default;
  PoseFusion(const PoseFusion&) = default;
  PoseFusion(PoseFusion&&) = default;
  PoseFusion& operator=(const PoseFusion&) = default;
  PoseFusion& operator=(PoseFusion&&) = default;
};

}  // namespace ilm
