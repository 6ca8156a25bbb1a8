#pragma once
// 2D rigid pose, the paper's (t_x, t_y, theta) (section "Pose Estimation").

#include <Eigen/Core>
#include <cmath>

namespace ilm {

/// Wraps an angle to (-pi, pi].
inline double wrap_angle(double angle_rad) {
  if (!std::isfinite(angle_rad)) return angle_rad;
  double a = std::remainder(angle_rad, 2.0 * M_PI);  // in [-pi, pi]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

/// Pose of a body frame in the world frame: p_world = R(theta) * p_body + t.
struct Pose2 {
  double x = 0.0;      ///< [m] t_x
  double y = 0.0;      ///< [m] t_y
  double theta = 0.0;  ///< [rad] heading, x axis of the body in the world

  Eigen::Vector2d translation() const { return {x, y}; }
  Eigen::Matrix2d rotation() const {
    const double c = std::cos(theta), s = std::sin(theta);
    Eigen::Matrix2d r;
    r << c, -s, s, c;
    return r;
  }
  /// p_world = R p_body + t
  Eigen::Vector2d transform(const Eigen::Vector2d& p_body) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {c * p_body.x() - s * p_body.y() + x, s * p_body.x() + c * p_body.y() + y};
  }
  /// p_body = R^T (p_world - t)
  Eigen::Vector2d inverse_transform(const Eigen::Vector2d& p_world) const {
    const double c = std::cos(theta), s = std::sin(theta);
    const double dx = p_world.x() - x, dy = p_world.y() - y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
  /// this * other: the pose of other's frame given in this frame, expressed in the world.
  Pose2 compose(const Pose2& other) const {
    const Eigen::Vector2d t = transform(other.translation());
    return {t.x(), t.y(), wrap_angle(theta + other.theta)};
  }
  bool is_finite() const { return std::isfinite(x) && std::isfinite(y) && std::isfinite(theta); }
};

/// Euclidean distance between the positions of two poses [m].
inline double position_distance(const Pose2& a, const Pose2& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

/// Absolute heading difference in [0, pi] [rad].
inline double heading_distance(const Pose2& a, const Pose2& b) {
  return std::abs(wrap_angle(a.theta - b.theta));
}

/// The pose mirrored through the centre spot: the field is point-symmetric, so a robot at
/// (x, y, theta) sees exactly what a robot at (-x, -y, theta + pi) sees (paper, "Global Localization").
inline Pose2 mirrored_through_centre(const Pose2& p) {
  return {-p.x, -p.y, wrap_angle(p.theta + M_PI)};
}

}  // namespace ilm
