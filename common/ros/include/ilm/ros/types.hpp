#pragma once
// Short names for the generated ROS 2 types (idl/ros, ilm_ros_msgs). Their C++ names are their DDS
// names, pkg::msg::dds_::Name_, because that is the type name ROS 2's rmw layers announce.

#include "ilm_ros_msgs/ilm_ros_msgs.h"

namespace ilm::ros {

using Time = builtin_interfaces::msg::dds_::Time_;
using Header = std_msgs::msg::dds_::Header_;
using Point = geometry_msgs::msg::dds_::Point_;
using Quaternion = geometry_msgs::msg::dds_::Quaternion_;
using Vector3 = geometry_msgs::msg::dds_::Vector3_;
using PoseWithCovarianceStamped = geometry_msgs::msg::dds_::PoseWithCovarianceStamped_;
using TransformStamped = geometry_msgs::msg::dds_::TransformStamped_;
using OdometryMsg = nav_msgs::msg::dds_::Odometry_;
using TFMessage = tf2_msgs::msg::dds_::TFMessage_;
using DiagnosticArray = diagnostic_msgs::msg::dds_::DiagnosticArray_;
using DiagnosticStatus = diagnostic_msgs::msg::dds_::DiagnosticStatus_;
using KeyValue = diagnostic_msgs::msg::dds_::KeyValue_;
using MarkingArray = soccer_vision_3d_msgs::msg::dds_::MarkingArray_;
using MarkingIntersection = soccer_vision_3d_msgs::msg::dds_::MarkingIntersection_;
using GoalpostArray = soccer_vision_3d_msgs::msg::dds_::GoalpostArray_;
using Goalpost = soccer_vision_3d_msgs::msg::dds_::Goalpost_;

}  // namespace ilm::ros
