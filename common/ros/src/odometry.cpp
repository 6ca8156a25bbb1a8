#include "ilm/ros/odometry.hpp"

#include <cmath>

#include "ilm/ros/stamp.hpp"

namespace ilm::ros {

std::optional<ilm::Odometry> from_ros(const OdometryMsg& sample, const OdometryLimits& limits,
                                      DropReason* reason) {
  const auto& twist = sample.twist().twist();
  ilm::Odometry odometry;
  odometry.v_forward = twist.linear().x();
  odometry.v_side = twist.linear().y();
  odometry.yaw_rate = twist.angular().z();
  DropReason why = DropReason::NonFinite;
  if (!std::isfinite(odometry.v_forward) || !std::isfinite(odometry.v_side) ||
      !std::isfinite(odometry.yaw_rate)) {
    why = DropReason::NonFinite;
  } else if (std::abs(odometry.v_forward) > limits.max_speed ||
             std::abs(odometry.v_side) > limits.max_speed ||
             std::abs(odometry.yaw_rate) > limits.max_yaw_rate || !is_valid(sample.header().stamp())) {
    why = DropReason::OutOfRange;
  } else {
    return odometry;
  }
  if (reason) *reason = why;
  return std::nullopt;
}

}  // namespace ilm::ros
