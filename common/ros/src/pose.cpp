#include "ilm/ros/pose.hpp"

#include <cmath>

namespace ilm::ros {
namespace {

// Index of (x, y, yaw) in ROS's (x, y, z, roll, pitch, yaw).
constexpr int kRosIndex[3] = {0, 1, 5};

bool finite(const Point& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}
bool finite(const Quaternion& q) {
  return std::isfinite(q.x()) && std::isfinite(q.y()) && std::isfinite(q.z()) && std::isfinite(q.w());
}

std::optional<Pose2> refuse(DropReason why, DropReason* reason) {
  if (reason) *reason = why;
  return std::nullopt;
}

}  // namespace

std::array<double, 36> planar_to_ros_covariance(const Eigen::Matrix3d& covariance) {
  std::array<double, 36> out{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      out[static_cast<std::size_t>(kRosIndex[r] * 6 + kRosIndex[c])] = covariance(r, c);
  for (const int unknown : {2, 3, 4}) out[static_cast<std::size_t>(unknown * 7)] = kUnknownVariance;
  return out;
}

Eigen::Matrix3d ros_to_planar_covariance(const std::array<double, 36>& covariance) {
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      out(r, c) = covariance[static_cast<std::size_t>(kRosIndex[r] * 6 + kRosIndex[c])];
  return out;
}

Quaternion yaw_to_quaternion(double yaw) {
  Quaternion q;
  q.x(0.0);
  q.y(0.0);
  q.z(std::sin(0.5 * yaw));
  q.w(std::cos(0.5 * yaw));
  return q;
}

double quaternion_to_yaw(const Quaternion& q) {
  // The heading of the rotated x axis projected on the ground (ZYX Euler yaw); scale-free.
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    q.w() * q.w() + q.x() * q.x() - q.y() * q.y() - q.z() * q.z());
}

PoseWithCovarianceStamped to_pose_with_covariance(const Pose2& pose, const Eigen::Matrix3d& covariance,
                                                  const Time& stamp, const std::string& frame_id) {
  PoseWithCovarianceStamped out;
  out.header().stamp(stamp);
  out.header().frame_id(frame_id);
  auto& position = out.pose().pose().position();
  position.x(pose.x);
  position.y(pose.y);
  position.z(0.0);
  out.pose().pose().orientation(yaw_to_quaternion(pose.theta));
  out.pose().covariance(planar_to_ros_covariance(covariance));
  return out;
}

std::optional<Pose2> set_pose_from_ros(const PoseWithCovarianceStamped& sample, const SetPoseLimits& limits,
                                       DropReason* reason) {
  const std::string& frame = sample.header().frame_id();
  if (!frame.empty() && frame != limits.map_frame) return refuse(DropReason::WrongFrame, reason);
  const Point& p = sample.pose().pose().position();
  const Quaternion& q = sample.pose().pose().orientation();
  if (!finite(p) || !finite(q)) return refuse(DropReason::NonFinite, reason);
  if (std::abs(p.x()) > limits.max_abs_coordinate || std::abs(p.y()) > limits.max_abs_coordinate)
    return refuse(DropReason::OutOfRange, reason);
  const double norm2 = q.x() * q.x() + q.y() * q.y() + q.z() * q.z() + q.w() * q.w();
  if (!(norm2 > 1e-12) || !std::isfinite(norm2)) return refuse(DropReason::BadQuaternion, reason);
  return Pose2{p.x(), p.y(), quaternion_to_yaw(q)};
}

}  // namespace ilm::ros
