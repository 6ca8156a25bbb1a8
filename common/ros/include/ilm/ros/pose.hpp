#pragma once
// The robot's pose as geometry_msgs/PoseWithCovarianceStamped, both ways: out on /ilm/pose from the
// fused state, in from /initialpose (rviz's "2D Pose Estimate", Foxglove's pose tool) as a set pose.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "ilm/core/model/pose2.hpp"
#include "ilm/ros/drops.hpp"
#include "ilm/ros/types.hpp"

namespace ilm::ros {

/// [m^2, rad^2] the variance of z, roll and pitch on /ilm/pose: a planar localizer knows nothing of
/// them, and REP 105 tools (robot_localization, Nav2's AMCL users) read a huge variance as "not
/// measured" rather than a zero, which claims certainty.
inline constexpr double kUnknownVariance = 1e6;

/// The 6 x 6 row-major covariance over (x, y, z, roll, pitch, yaw) of a planar 3 x 3 over
/// (x, y, yaw): xx at 0, xy at 1 and 6, yy at 7, x-yaw at 5 and 30, y-yaw at 11 and 31, yaw-yaw
/// at 35; z, roll, pitch kUnknownVariance on the diagonal and uncorrelated.
std::array<double, 36> planar_to_ros_covariance(const Eigen::Matrix3d& covariance);
/// The (x, y, yaw) block of a ROS 6 x 6 covariance.
Eigen::Matrix3d ros_to_planar_covariance(const std::array<double, 36>& covariance);

/// (0, 0, sin(yaw/2), cos(yaw/2)) and back (the yaw of any rotation, also one with roll or pitch).
Quaternion yaw_to_quaternion(double yaw);
double quaternion_to_yaw(const Quaternion& q);

/// /ilm/pose: the fused pose T_map_body with its covariance, stamped with the fused state's stamp,
/// in `frame_id` ("map").
PoseWithCovarianceStamped to_pose_with_covariance(const Pose2& pose, const Eigen::Matrix3d& covariance,
                                                  const Time& stamp, const std::string& frame_id);

struct SetPoseLimits {
  std::string map_frame = "map";     ///< the frame the pose must be in ("" is taken as this frame)
  double max_abs_coordinate = 20.0;  ///< [m] |x| and |y| beyond this are on no RoboCup field
};

/// The pose an /initialpose sample asks for, or nullopt (and `reason`) when it is malformed:
/// non-finite numbers, a position beyond the limits, a zero quaternion, another frame than the map.
std::optional<Pose2> set_pose_from_ros(const PoseWithCovarianceStamped& sample, const SetPoseLimits& limits,
                                       DropReason* reason = nullptr);

}  // namespace ilm::ros
