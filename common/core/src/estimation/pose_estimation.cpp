#include "ilm/core/estimation/pose_estimation.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "estimation/rigid_transform.hpp"

namespace ilm {
namespace {

// Relative size under which the cross-covariance is treated as zero (all body points coincide).
constexpr double kDegenerateTolerance = 1e-12;
// Determinant over diagonal product below which fit_covariance calls the information singular.
constexpr double kSingularInformation = 1e-12;

double weight_at(const double* weights, int i) {
  return weights ? weights[i] : 1.0;
}

/// 1 when pair i cannot be used: a coordinate or the weight is not finite, or the weight is
/// negative. Integer bits, so a caller can fold it into a pass without a branch per test.
unsigned invalid_pair(const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world, const double* weights,
                      int i) {
  const double w = weight_at(weights, i);
  return static_cast<unsigned>(!std::isfinite(p_body[i].x())) |
         static_cast<unsigned>(!std::isfinite(p_body[i].y())) |
         static_cast<unsigned>(!std::isfinite(p_world[i].x())) |
         static_cast<unsigned>(!std::isfinite(p_world[i].y())) | static_cast<unsigned>(!std::isfinite(w)) |
         static_cast<unsigned>(w < 0.0);
}

/// Checks the inputs and counts the pairs that carry weight.
PoseFitStatus check_inputs(const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world,
                           const double* weights, int count, int& weighted_pairs) {
  weighted_pairs = 0;
  for (int i = 0; i < count; ++i) {
    const double w = weight_at(weights, i);
    if (invalid_pair(p_body, p_world, weights, i)) return PoseFitStatus::InvalidInput;
    weighted_pairs += w > 0.0 ? 1 : 0;
  }
  return weighted_pairs < 2 ? PoseFitStatus::TooFewPoints : PoseFitStatus::Ok;
}

}  // namespace

PoseFit estimate_pose(PoseEstimator method, const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world,
                      const double* weights, int count) {
  return method == PoseEstimator::Dlt ? estimate_pose_dlt(p_body, p_world, weights, count)
                                      : estimate_pose_kabsch(p_body, p_world, weights, count);
}

PoseFit estimate_pose_kabsch(const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world,
                             const double* weights, int count) {
  detail::RigidTransform unused;
  return detail::fit_kabsch(p_body, p_world, weights, count, unused);
}

namespace detail {

// Kabsch in 2D: with centred points a_i = p_body_i - mean_b, b_i = p_world_i - mean_w the optimal
// rotation maximizes sum w_i b_i . R a_i, which gives theta = atan2(sum w a x b, sum w a . b).
// The rotation's cosine and sine are (dot, cross) / |(dot, cross)|, so the translation and the
// caller's transform need no cos/sin of theta (a libm sincos each, a twentieth of a frame), and a
// caller that only applies the fit needs no atan2 either.
PoseFitStatus fit_kabsch_transform(const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world,
                                   const double* weights, int count, RigidTransform& transform,
                                   double* heading) {
  // check_inputs() in the same pass as the means (one loop, one branch per pair fewer): the sums
  // of a bad input are computed and thrown away.
  double w_sum = 0.0;
  Eigen::Vector2d mean_body = Eigen::Vector2d::Zero(), mean_world = Eigen::Vector2d::Zero();
  int weighted_pairs = 0;
  unsigned invalid = 0;
  for (int i = 0; i < count; ++i) {
    const double w = weight_at(weights, i);
    invalid |= invalid_pair(p_body, p_world, weights, i);
    weighted_pairs += w > 0.0 ? 1 : 0;
    w_sum += w;
    mean_body += w * p_body[i];
    mean_world += w * p_world[i];
  }
  if (invalid) return PoseFitStatus::InvalidInput;
  if (weighted_pairs < 2) return PoseFitStatus::TooFewPoints;
  mean_body /= w_sum;
  mean_world /= w_sum;

  double dot = 0.0, cross = 0.0, spread = 0.0;
  for (int i = 0; i < count; ++i) {
    const double w = weight_at(weights, i);
    const Eigen::Vector2d a = p_body[i] - mean_body, b = p_world[i] - mean_world;
    dot += w * a.dot(b);
    cross += w * (a.x() * b.y() - a.y() * b.x());
    spread += w * a.squaredNorm();
  }
  // Coordinates near the double range overflow the sums: no finite answer exists, say so.
  if (!std::isfinite(dot) || !std::isfinite(cross) || !std::isfinite(spread))
    return PoseFitStatus::Degenerate;
  // atan2(0, 0) has no direction. (Tested as two comparisons: hypot(dot, cross) == 0 says the
  // same, finite sums given, at the price of a libm call per estimate.)
  if (spread <= kDegenerateTolerance * w_sum * (1.0 + mean_body.squaredNorm()) ||
      (dot == 0.0 && cross == 0.0))
    return PoseFitStatus::Degenerate;

  // Scaled by the larger magnitude first, so the squares cannot overflow (nor underflow to zero).
  const double scale = std::max(std::abs(dot), std::abs(cross));
  const double dot_s = dot / scale, cross_s = cross / scale;
  const double length = std::sqrt(dot_s * dot_s + cross_s * cross_s);
  const double c = dot_s / length, s = cross_s / length;
  const double x = mean_world.x() - (c * mean_body.x() - s * mean_body.y());
  const double y = mean_world.y() - (s * mean_body.x() + c * mean_body.y());
  // (The heading of finite sums is finite: only the translation can fail.)
  if (!std::isfinite(x) || !std::isfinite(y)) return PoseFitStatus::Degenerate;
  transform = RigidTransform(c, s, x, y);
  if (heading) *heading = std::atan2(cross, dot);
  return PoseFitStatus::Ok;
}

PoseFit fit_kabsch(const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world, const double* weights,
                   int count, RigidTransform& transform) {
  double theta = 0.0;
  const PoseFitStatus status = fit_kabsch_transform(p_body, p_world, weights, count, transform, &theta);
  if (status != PoseFitStatus::Ok) return {status, {}};
  return {PoseFitStatus::Ok, {transform.x, transform.y, theta}};
}

}  // namespace detail

// DLT: p_world = [a -b; b a] p_body + t is linear in z = (a, b, t_x, t_y). Each pair adds two rows
//   [px -py 1 0] z = qx,   [py px 0 1] z = qy
// and the weighted normal equations (4 x 4) are solved directly; theta = atan2(b, a). Unlike Kabsch
// it does not constrain a^2 + b^2 = 1, so under noise its translation differs slightly.
PoseFit estimate_pose_dlt(const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world,
                          const double* weights, int count) {
  int weighted_pairs = 0;
  const PoseFitStatus input = check_inputs(p_body, p_world, weights, count, weighted_pairs);
  if (input != PoseFitStatus::Ok) return {input, {}};

  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  for (int i = 0; i < count; ++i) {
    const double w = weight_at(weights, i);
    const Eigen::Vector4d row_x(p_body[i].x(), -p_body[i].y(), 1.0, 0.0);
    const Eigen::Vector4d row_y(p_body[i].y(), p_body[i].x(), 0.0, 1.0);
    normal.noalias() += w * (row_x * row_x.transpose() + row_y * row_y.transpose());
    rhs.noalias() += w * (row_x * p_world[i].x() + row_y * p_world[i].y());
  }
  const Eigen::LDLT<Eigen::Matrix4d> ldlt(normal);
  // All body points coinciding makes the normal matrix singular: (a, b) is then undetermined.
  const double pivot_scale = normal.diagonal().cwiseAbs().maxCoeff();
  if (ldlt.info() != Eigen::Success ||
      ldlt.vectorD().cwiseAbs().minCoeff() <= kDegenerateTolerance * pivot_scale)
    return {PoseFitStatus::Degenerate, {}};
  const Eigen::Vector4d z = ldlt.solve(rhs);
  if (!z.allFinite() || (z(0) == 0.0 && z(1) == 0.0)) return {PoseFitStatus::Degenerate, {}};
  return {PoseFitStatus::Ok, {z(2), z(3), std::atan2(z(1), z(0))}};
}

PoseFit translation_only_fit(double theta, const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world,
                             const double* weights, int count) {
  if (!std::isfinite(theta)) return {PoseFitStatus::InvalidInput, {}};
  Pose2 pose{0.0, 0.0, wrap_angle(theta)};
  const Eigen::Matrix2d r = pose.rotation();
  double w_sum = 0.0;
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  for (int i = 0; i < count; ++i) {
    const double w = weight_at(weights, i);
    if (!p_body[i].allFinite() || !p_world[i].allFinite() || !std::isfinite(w) || w < 0.0)
      return {PoseFitStatus::InvalidInput, {}};
    w_sum += w;
    t += w * (p_world[i] - r * p_body[i]);
  }
  if (w_sum <= 0.0) return {PoseFitStatus::TooFewPoints, {}};
  pose.x = t.x() / w_sum;
  pose.y = t.y() / w_sum;
  return {PoseFitStatus::Ok, pose};
}

namespace detail {

Eigen::Matrix3d fit_covariance(const RigidTransform& to_world, const Eigen::Vector2d* p_body,
                               const Eigen::Vector2d* p_world, const double* weights, int count,
                               double min_sigma, const double* squared_residuals) {
  // J_i = [I | dR/dtheta p_body_i] with dR/dtheta p = (-s px - c py, c px - s py) = g, so
  // J^T J = [I g; g^T |g|^2] and the sum over pairs needs four running sums (no 3 x 3 product per
  // pair; that product was most of this function's time).
  double w_sum = 0.0, gx_sum = 0.0, gy_sum = 0.0, g_sq_sum = 0.0, weighted_sq_residual = 0.0;
  for (int i = 0; i < count; ++i) {
    const double w = weight_at(weights, i);
    const double px = p_body[i].x(), py = p_body[i].y();
    const double gx = -to_world.s * px - to_world.c * py, gy = to_world.c * px - to_world.s * py;
    w_sum += w;
    gx_sum += w * gx;
    gy_sum += w * gy;
    g_sq_sum += w * (gx * gx + gy * gy);
    weighted_sq_residual +=
        w * (squared_residuals ? squared_residuals[i] : (to_world(p_body[i]) - p_world[i]).squaredNorm());
  }
  Eigen::Matrix3d information;
  information << w_sum, 0.0, gx_sum, 0.0, w_sum, gy_sum, gx_sum, gy_sum, g_sq_sum;
  const int dof = 2 * count - 3;
  // Normalized weights: sigma^2 estimates the variance of a unit-weight coordinate.
  double sigma_sq = dof > 0 && w_sum > 0.0 ? weighted_sq_residual / dof : 0.0;
  sigma_sq = std::max(sigma_sq, min_sigma * min_sigma);
  // The information matrix is symmetric positive semi-definite, so 0 <= det <= the product of its
  // diagonal (Hadamard): their ratio is a scale-free test of invertibility. It is singular when
  // every body point coincides (the heading is unobservable) or no pair carries weight. A 3 x 3
  // inverse by cofactors (Eigen's fixed-size inverse) instead of a pivoting LU: this runs once per
  // frame, and the LU was a tenth of the typed-matching frame time.
  const double det = information.determinant();
  const double diagonal_product = information(0, 0) * information(1, 1) * information(2, 2);
  if (!(det > kSingularInformation * diagonal_product))
    return Eigen::Matrix3d::Identity() * 1e6;  // unobservable: say so with a huge variance
  return sigma_sq * information.inverse();
}

}  // namespace detail

Eigen::Matrix3d fit_covariance(const Pose2& pose, const Eigen::Vector2d* p_body,
                               const Eigen::Vector2d* p_world, const double* weights, int count,
                               double min_sigma) {
  // One cos/sin for the whole fit instead of one per pair (pose.rotation() and pose.transform()).
  return detail::fit_covariance(detail::RigidTransform(pose), p_body, p_world, weights, count, min_sigma);
}

}  // namespace ilm
