#include "ilm/core/fusion/in_order_ekf_fusion.hpp"

#include <cmath>
#include <limits>

namespace ilm {
namespace {

FusionOutcome outcome_of(CorrectionOutcome outcome) {
  switch (outcome) {
    case CorrectionOutcome::Applied:
      return FusionOutcome::Applied;
    case CorrectionOutcome::Gated:
      return FusionOutcome::Gated;
    case CorrectionOutcome::Reset:
      return FusionOutcome::Reset;
    case CorrectionOutcome::Invalid:
      break;
  }
  return FusionOutcome::Invalid;
}

}  // namespace

InOrderEkfFusion::InOrderEkfFusion(const EkfConfig& config)
    : ekf_(config), time_(-std::numeric_limits<double>::infinity()) {}

void InOrderEkfFusion::advance_to(double t) {
  if (have_odometry_ && t > time_) ekf_.predict(odometry_, t - time_);
  if (t > time_) time_ = t;
}

FusionOutcome InOrderEkfFusion::add_odometry(double t, const Odometry& odometry) {
  if (!std::isfinite(t) || !odometry.is_finite()) return FusionOutcome::Invalid;
  advance_to(t);
  odometry_ = odometry;
  have_odometry_ = true;
  return FusionOutcome::Predicted;
}

FusionOutcome InOrderEkfFusion::add_estimate(double t, const Pose2& z, const Eigen::Matrix3d& r) {
  if (!std::isfinite(t) || !z.is_finite() || !r.allFinite()) return FusionOutcome::Invalid;
  advance_to(t);
  return outcome_of(ekf_.correct(z, r));
}

FusionOutcome InOrderEkfFusion::restore(double t, const Pose2& pose, const Eigen::Matrix3d& covariance) {
  if (!std::isfinite(t) || !pose.is_finite() || !covariance.allFinite()) return FusionOutcome::Invalid;
  advance_to(t);
  ekf_.reset(pose, covariance);
  return FusionOutcome::Reset;
}

void InOrderEkfFusion::reset(const Pose2& pose, const Eigen::Matrix3d& covariance, double t) {
  ekf_.reset(pose, covariance);
  time_ = t;
}

}  // namespace ilm
