#pragma once
// Closed-form 2D pose from matched point pairs (paper, "Pose Estimation"): find (t_x, t_y, theta)
// minimizing sum_i w_i |R(theta) p_body_i + t - p_world_i|^2.

#include <Eigen/Core>

#include "ilm/core/model/pose2.hpp"

namespace ilm {

enum class PoseEstimator {
  Kabsch,  ///< weighted Kabsch / Umeyama without scale: exact least-squares rigid fit
  Dlt,     ///< direct linear transform: linear least squares for [a -b; b a] and t, then theta = atan2(b, a)
};

enum class PoseFitStatus {
  Ok,
  TooFewPoints,  ///< fewer than two pairs with positive weight: rotation is undetermined
  Degenerate,    ///< all body points coincide (or weights vanish): rotation is undetermined
  InvalidInput,  ///< a non-finite coordinate or a negative / non-finite weight
};

struct PoseFit {
  PoseFitStatus status = PoseFitStatus::TooFewPoints;
  Pose2 pose;  ///< valid only when status == Ok
};

/// Pairs are given as parallel arrays; `weights` may be null (all weights 1).
/// With exactly one pair the result is TooFewPoints: a single point fixes position only given a
/// heading, and the caller decides whether to keep its prior heading (see translation_only_fit).
PoseFit estimate_pose(PoseEstimator method, const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world,
                      const double* weights, int count);

PoseFit estimate_pose_kabsch(const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world,
                             const double* weights, int count);
PoseFit estimate_pose_dlt(const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world,
                          const double* weights, int count);

/// Pose with the given heading whose translation best fits the pairs (defined for count >= 1).
PoseFit translation_only_fit(double theta, const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world,
                             const double* weights, int count);

/// First-order covariance of (x, y, theta) for a rigid fit: sigma^2 (J^T W J)^-1 with
/// J_i = [I, dR/dtheta p_body_i], sigma^2 from the weighted residuals over (2n - 3) degrees of
/// freedom, floored at min_sigma^2 so that noiseless data does not claim a perfect pose.
Eigen::Matrix3d fit_covariance(const Pose2& pose, const Eigen::Vector2d* p_body,
                               const Eigen::Vector2d* p_world, const double* weights, int count,
                               double min_sigma);

}  // namespace ilm
