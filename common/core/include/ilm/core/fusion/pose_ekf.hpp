#pragma once
// Extended Kalman filter on the paper's motion model (paper, "Filtering"):
//   X_{k+1} = X_k + R3(theta_k) U_k dt + W_k,  U = (v_forward, v_side, yaw_rate) in the body frame,
//   Z_k = X_k + V_k  (ILM measures the pose directly).
// Correction is gated on the Mahalanobis distance so that a wrong ILM pose (mismatched frame,
// mirrored pose) does not pull the state away.

#include <Eigen/Core>

#include "ilm/core/model/pose2.hpp"

namespace ilm {

struct Odometry {
  double v_forward = 0.0;  ///< [m/s] body x
  double v_side = 0.0;     ///< [m/s] body y (left)
  double yaw_rate = 0.0;   ///< [rad/s]
  bool is_finite() const;
};

struct EkfConfig {
  /// Process noise as a random walk density: variance added per second of prediction.
  double position_noise_density = 0.015;  ///< [m^2/s] per axis
  double heading_noise_density = 0.015;   ///< [rad^2/s]
  /// Chi-square gate for a 3-dof correction (0.999 quantile = 16.27); 0 disables gating.
  double mahalanobis_gate = 16.27;
  /// After this many consecutive gated-out corrections the filter accepts the next estimate
  /// (reset to it): the pose was lost, and refusing every measurement would never recover.
  int reset_after_rejections = 10;
  double max_prediction_step = 0.5;  ///< [s] longer gaps are split so the model stays accurate
};

enum class CorrectionOutcome { Applied, Gated, Reset, Invalid };

class PoseEkf {
 public:
  explicit PoseEkf(const EkfConfig& config = {});

  void reset(const Pose2& pose, const Eigen::Matrix3d& covariance);
  bool initialized() const { return initialized_; }

  /// Integrates odometry for dt seconds (ignored before initialization or when not finite).
  void predict(const Odometry& u, double dt);
  /// Adds `variance` (x, y, theta) to the covariance's diagonal without moving the pose: time of
  /// unknown motion (no odometry). The heading's variance grows to pi^2 at most (a heading
  /// spread over the whole circle is as uncertain as it gets). Ignored before initialization.
  void inflate(const Eigen::Vector3d& variance);
  /// Fuses a pose measurement with covariance R.
  CorrectionOutcome correct(const Pose2& z, const Eigen::Matrix3d& measurement_covariance);

  const Pose2& pose() const { return pose_; }
  const Eigen::Matrix3d& covariance() const { return covariance_; }
  /// Mahalanobis distance squared of the last correction attempt.
  double last_mahalanobis_sq() const { return last_mahalanobis_sq_; }

 private:
  void predict_step(const Odometry& u, double dt);

  EkfConfig config_;
  bool initialized_ = false;
  Pose2 pose_;
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Identity();
  int consecutive_rejections_ = 0;
  double last_mahalanobis_sq_ = 0.0;
};

}  // namespace ilm
