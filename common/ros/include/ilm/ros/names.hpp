#pragma once
// ROS 2 names as DDS sees them (rmw_fastrtps_shared_cpp's namespace_prefix.cpp and
// type_support_common.hpp; rmw_cyclonedds_cpp does the same): the ROS topic `/ns/name` is the DDS
// topic `rt/ns/name`, and the type `pkg/msg/Name` the DDS type `pkg::msg::dds_::Name_`.

#include <optional>
#include <string>
#include <string_view>

namespace ilm::ros {

/// A ROS namespace as --namespace takes it: "" (none), or names of [A-Za-z0-9_] (not starting with
/// a digit) separated by '/', with or without a leading '/'. Returns it normalized ("" or "/a/b"),
/// nullopt when it is no valid namespace.
std::optional<std::string> normalize_namespace(std::string_view ns);

/// The ROS topic name of `topic` ("/ilm/pose" or "ilm/pose") under the normalized namespace `ns`
/// ("" or "/robot1"): "/ilm/pose", "/robot1/ilm/pose". The bridge puts every topic of a robot under
/// its namespace, /tf and /initialpose too (as namespaced multi-robot ROS setups remap them).
std::string ros_topic(std::string_view ns, std::string_view topic);

/// The DDS topic of a ROS topic name: "/ns/x" -> "rt/ns/x".
std::string dds_topic(std::string_view ros_topic_name);

/// The DDS type of a ROS type: "geometry_msgs/msg/Pose" -> "geometry_msgs::msg::dds_::Pose_".
/// Empty for a name that is not pkg/msg/Name.
std::string dds_type(std::string_view ros_type);

}  // namespace ilm::ros
