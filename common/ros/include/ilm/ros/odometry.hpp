#pragma once
// nav_msgs/Odometry as the core's odometry: the twist, which nav_msgs gives in the child frame (the
// robot's body: x forward, y left), is exactly our body-frame velocities.

#include <optional>

#include "ilm/core/fusion/pose_ekf.hpp"
#include "ilm/ros/drops.hpp"
#include "ilm/ros/types.hpp"

namespace ilm::ros {

struct OdometryLimits {
  double max_speed = 5.0;      ///< [m/s] |v_forward| and |v_side|: no humanoid walks faster
  double max_yaw_rate = 20.0;  ///< [rad/s] a fall spins the torso fast, but not this fast
};

/// v_forward = twist.linear.x, v_side = twist.linear.y, yaw_rate = twist.angular.z; nullopt (and
/// `reason`) for non-finite values, speeds beyond the limits or an invalid stamp.
std::optional<ilm::Odometry> from_ros(const OdometryMsg& sample, const OdometryLimits& limits,
                                      DropReason* reason = nullptr);

}  // namespace ilm::ros
