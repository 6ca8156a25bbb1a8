#pragma once
// Internal: Pose2::transform with the rotation's cosine and sine computed once per pose instead of
// once per point. One ILM frame transforms every observation by the same pose several times
// (association, scoring, outlier dropping, the covariance), and the sincos call was a fifth of the
// frame time. The formula is Pose2::transform's, term for term, so from RigidTransform(pose) the
// result is the same bits. fit_kabsch's transform has the fit's own rotation instead, an ulp or so
// from cos and sin of its theta.

#include <Eigen/Core>
#include <cmath>

#include "ilm/core/estimation/pose_estimation.hpp"
#include "ilm/core/model/pose2.hpp"

namespace ilm::detail {

struct RigidTransform {
  RigidTransform() = default;  ///< the identity
  explicit RigidTransform(const Pose2& pose)
      : c(std::cos(pose.theta)), s(std::sin(pose.theta)), x(pose.x), y(pose.y) {}
  /// A rotation given by its cosine and sine (c^2 + s^2 = 1 to rounding) and a translation.
  RigidTransform(double cos_theta, double sin_theta, double tx, double ty)
      : c(cos_theta), s(sin_theta), x(tx), y(ty) {}

  /// R p_body: the body-frame vector in world axes.
  Eigen::Vector2d rotate(const Eigen::Vector2d& p_body) const {
    return {c * p_body.x() - s * p_body.y(), s * p_body.x() + c * p_body.y()};
  }
  /// p_world = R p_body + t, exactly as Pose2::transform evaluates it (the same operations in the
  /// same order as rotate() then the translation).
  Eigen::Vector2d operator()(const Eigen::Vector2d& p_body) const {
    const Eigen::Vector2d r = rotate(p_body);
    return {r.x() + x, r.y() + y};
  }

  double c = 1.0, s = 0.0, x = 0.0, y = 0.0;
};

/// The Kabsch fit as a transform only, its rotation from the fit's sums: no libm call unless
/// `heading` asks for the pose's theta (atan2). RANSAC's hypotheses are only applied, never
/// reported. `transform` (and `heading`) are written only on Ok.
PoseFitStatus fit_kabsch_transform(const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world,
                                   const double* weights, int count, RigidTransform& transform,
                                   double* heading = nullptr);

/// estimate_pose_kabsch that also gives the fitted pose's transform, its rotation taken from the
/// fit's sums (within about an ulp of cos and sin of the returned theta) rather than from a sincos.
/// `transform` is written only on Ok.
PoseFit fit_kabsch(const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world, const double* weights,
                   int count, RigidTransform& transform);

/// ilm::fit_covariance at a pose whose transform the caller already has, and, unless null, the
/// pairs' squared residuals at it ((to_world(p_body) - p_world).squaredNorm(), as it would compute).
Eigen::Matrix3d fit_covariance(const RigidTransform& to_world, const Eigen::Vector2d* p_body,
                               const Eigen::Vector2d* p_world, const double* weights, int count,
                               double min_sigma, const double* squared_residuals = nullptr);

}  // namespace ilm::detail
