#pragma once
// /ilm/status (diagnostic_msgs/DiagnosticArray: what rqt_robot_monitor and Foxglove's diagnostics
// panel show) and the map -> odom transform on /tf (tf2_msgs/TFMessage), from the fused state.

#include <Eigen/Core>
#include <string>

#include "ilm/core/model/pose2.hpp"
#include "ilm/ros/types.hpp"

namespace ilm::ros {

struct LocalizationStatus {
  std::string robot_id;
  bool localized = false;
  std::string active_solver;  ///< "" until fusion applied an estimate
  double quality = 0.0;       ///< (0, 1] from the covariance (team_pose_quality); 0 when not localized
};

/// One DiagnosticStatus named "ilm/localization", hardware_id the robot id, level OK when
/// localized and WARN otherwise, with the keys localized ("true"/"false"), active_solver and
/// quality (3 decimals).
DiagnosticArray to_diagnostics(const LocalizationStatus& status, const Time& stamp);

/// T_map_odom = T_map_body * T_odom_body^-1 as a TransformStamped from `map_frame` to `odom_frame`
/// (REP 105: the localizer publishes map -> odom, the odometry odom -> base_footprint).
TransformStamped map_to_odom(const Pose2& map_body, const Pose2& odom_body, const Time& stamp,
                             const std::string& map_frame, const std::string& odom_frame);

}  // namespace ilm::ros
