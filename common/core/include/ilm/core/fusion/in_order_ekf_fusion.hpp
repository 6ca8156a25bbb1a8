#pragma once
// The EKF on odometry and pose estimates fed in stamp order, without a history (paper,
// "Filtering"): odometry is integrated as it comes (zero-order hold: a sample's velocity holds
// until the next sample, with no timeout), and an estimate corrects the state where it is. This is
// the fusion ilm-localize runs on a log by default, where frames and odometry already come in
// stamp order: advance_to() predicts the state to a frame's stamp before the frame is localized, so
// the frame's guess is the pose at its exposure.
//
// Unlike EkfFusion it does not place a late estimate at its stamp (the estimate corrects the
// newest state) and it checks its input only for finiteness; a service, whose estimates arrive
// after the odometry of their frame, uses EkfFusion. No allocation.

#include <Eigen/Core>

#include "ilm/core/fusion/pose_ekf.hpp"
#include "ilm/core/fusion/pose_fusion.hpp"
#include "ilm/core/model/pose2.hpp"

namespace ilm {

class InOrderEkfFusion final : public PoseFusion {
 public:
  explicit InOrderEkfFusion(const EkfConfig& config = {});

  /// Predicts to t with the velocity held so far, then holds this sample's.
  FusionOutcome add_odometry(double t, const Odometry& odometry) override;
  /// Predicts to t (when t is newer than the state), then corrects; the first estimate initializes.
  FusionOutcome add_estimate(double t, const Pose2& z, const Eigen::Matrix3d& r) override;
  /// Predicts to t, then takes `pose` as it is.
  FusionOutcome restore(double t, const Pose2& pose, const Eigen::Matrix3d& covariance) override;
  void reset(const Pose2& pose, const Eigen::Matrix3d& covariance, double t) override;
  /// Predicts to t with the held velocity (nothing when t is not newer than the state).
  void advance_to(double t) override;

  bool initialized() const override { return ekf_.initialized(); }
  const Pose2& pose() const override { return ekf_.pose(); }
  const Eigen::Matrix3d& covariance() const override { return ekf_.covariance(); }
  double time() const override { return time_; }

 private:
  PoseEkf ekf_;
  bool have_odometry_ = false;
  Odometry odometry_;  ///< the velocity held since the last sample
  double time_;        ///< [s] the time the state refers to; -inf before any event
};

}  // namespace ilm
