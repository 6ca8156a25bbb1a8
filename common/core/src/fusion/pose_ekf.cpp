#include "ilm/core/fusion/pose_ekf.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "fusion/prediction_steps.hpp"

namespace ilm {

bool Odometry::is_finite() const {
  return std::isfinite(v_forward) && std::isfinite(v_side) && std::isfinite(yaw_rate);
}

PoseEkf::PoseEkf(const EkfConfig& config) : config_(config) {}

void PoseEkf::reset(const Pose2& pose, const Eigen::Matrix3d& covariance) {
  pose_ = pose;
  covariance_ = covariance;
  initialized_ = true;
  consecutive_rejections_ = 0;
}

void PoseEkf::predict(const Odometry& u, double dt) {
  if (!initialized_ || !u.is_finite() || !std::isfinite(dt) || dt <= 0.0) return;
  detail::for_each_prediction_step(dt, config_.max_prediction_step, [&](double h) { predict_step(u, h); });
}

void PoseEkf::predict_step(const Odometry& u, double dt) {
  const double c = std::cos(pose_.theta), s = std::sin(pose_.theta);
  // Jacobian of the motion model with respect to the state.
  Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
  f(0, 2) = (-s * u.v_forward - c * u.v_side) * dt;
  f(1, 2) = (c * u.v_forward - s * u.v_side) * dt;
  pose_.x += (c * u.v_forward - s * u.v_side) * dt;
  pose_.y += (s * u.v_forward + c * u.v_side) * dt;
  pose_.theta = wrap_angle(pose_.theta + u.yaw_rate * dt);
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  q(0, 0) = q(1, 1) = config_.position_noise_density * dt;
  q(2, 2) = config_.heading_noise_density * dt;
  covariance_ = f * covariance_ * f.transpose() + q;
}

void PoseEkf::inflate(const Eigen::Vector3d& variance) {
  if (!initialized_ || !variance.allFinite()) return;
  covariance_(0, 0) += std::max(variance.x(), 0.0);
  covariance_(1, 1) += std::max(variance.y(), 0.0);
  const double heading = covariance_(2, 2) + std::max(variance.z(), 0.0);
  covariance_(2, 2) = std::min(heading, std::max(covariance_(2, 2), M_PI * M_PI));
}

CorrectionOutcome PoseEkf::correct(const Pose2& z, const Eigen::Matrix3d& r) {
  if (!z.is_finite() || !r.allFinite()) return CorrectionOutcome::Invalid;
  if (!initialized_) {
    reset(z, r);
    return CorrectionOutcome::Reset;
  }
  Eigen::Vector3d innovation(z.x - pose_.x, z.y - pose_.y, wrap_angle(z.theta - pose_.theta));
  const Eigen::Matrix3d s = covariance_ + r;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(s);
  if (!lu.isInvertible()) return CorrectionOutcome::Invalid;
  const Eigen::Matrix3d s_inv = lu.inverse();
  last_mahalanobis_sq_ = innovation.dot(s_inv * innovation);
  if (config_.mahalanobis_gate > 0.0 && last_mahalanobis_sq_ > config_.mahalanobis_gate) {
    if (++consecutive_rejections_ <= config_.reset_after_rejections || config_.reset_after_rejections <= 0)
      return CorrectionOutcome::Gated;
    reset(z, r);
    return CorrectionOutcome::Reset;
  }
  consecutive_rejections_ = 0;
  const Eigen::Matrix3d k = covariance_ * s_inv;
  const Eigen::Vector3d dx = k * innovation;
  pose_.x += dx.x();
  pose_.y += dx.y();
  pose_.theta = wrap_angle(pose_.theta + dx.z());
  // Joseph form keeps the covariance symmetric positive definite.
  const Eigen::Matrix3d i_k = Eigen::Matrix3d::Identity() - k;
  covariance_ = i_k * covariance_ * i_k.transpose() + k * r * k.transpose();
  return CorrectionOutcome::Applied;
}

}  // namespace ilm
