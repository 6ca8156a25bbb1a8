#pragma once
// The ros2msg schema text of the ROS 2 types of idl/ros, as MCAP's ros2 profile and rosbag2 store
// it: the type's .msg text, then each type it uses (depth first, each once) after a line of 80 '='
// and a line "MSG: pkg/Name". Generated from the same .msg files as the DDS types.

#include <string_view>
#include <vector>

namespace ilm::ros {

/// The schema text of `type` ("geometry_msgs/msg/PoseWithCovarianceStamped"); empty for a type
/// that idl/ros does not hold.
std::string_view ros2msg_schema(std::string_view type);

/// Every type idl/ros holds, as pkg/msg/Name.
std::vector<std::string_view> ros2msg_types();

}  // namespace ilm::ros
