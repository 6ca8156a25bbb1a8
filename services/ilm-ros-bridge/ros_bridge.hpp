#pragma once
// ilm-ros-bridge's node: one robot's topics as a ROS 2 node on rmw_fastrtps_cpp or
// rmw_cyclonedds_cpp sees them (DDS topic rt/<ns>/<name>, types pkg::msg::dds_::Name_, no key,
// SHARED ownership, default partition, plain CDR; QoS from the ros/... profiles of topics.xml).
//   out: fused_state -> <ns>/ilm/pose (PoseWithCovarianceStamped, when localized), <ns>/ilm/status
//        (DiagnosticArray, once a second), <ns>/tf (map -> odom, with an odometry frame)
//   in:  <ns>/initialpose -> control (set pose); <ns>/vision/markings, <ns>/vision/goalposts ->
//        detections; <ns>/odom (nav_msgs/Odometry) -> odometry
// Malformed ROS samples are dropped and counted by reason in `health` (common/ros: drops.hpp).

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/health_reporter.hpp"
#include "ilm/dds/service.hpp"
#include "ilm/ros/drops.hpp"
#include "ilm/ros/odometry.hpp"
#include "ilm/ros/pose.hpp"
#include "ilm/ros/vision.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "ilm_ros_msgs/ilm_ros_msgsPubSubTypes.h"

namespace ilm {

struct RosBridgeConfig {
  std::string robot_id = "robot1";
  std::string process_name = "ilm-ros-bridge";
  std::string ros_namespace;      ///< normalized: "" or "/robot1" (ilm::ros::normalize_namespace)
  std::string map_frame = "map";  ///< frame_id of /ilm/pose; /initialpose must be in it
  std::string odom_frame;         ///< "": no /tf; else map -> odom from nav_msgs/Odometry's pose in it
  ros::VisionLimits vision;       ///< body frame, unknown confidence, coordinate bound
  ros::OdometryLimits odometry;
};

/// Counters of one ROS input, for the health detail.
struct RosInputCounts {
  std::uint64_t samples = 0;    ///< taken
  std::uint64_t forwarded = 0;  ///< that became a sample of ours
};

class RosBridge : public dds::ServiceApplication {
 public:
  RosBridge(dds::Participant& participant, const RosBridgeConfig& config);
  void stop() override;

  /// "pose=N status=N markings=N/M ... drops: non_finite=2 ...": the health detail.
  std::string detail() const;

 private:
  bool tick() override;
  void publish_health() override;

  void on_fused_state(const msg::FusedState& state);
  void on_initial_pose(const ros::PoseWithCovarianceStamped& sample);
  void on_markings(const ros::MarkingArray& sample);
  void on_goalposts(const ros::GoalpostArray& sample);
  void on_odometry(const ros::OdometryMsg& sample);
  /// Publishes the observations of a vision sample stamped `stamp` on `detections`. Under mutex_.
  void publish_detections_locked(const ros::Time& stamp, const ros::VisionConversion& conversion);
  void count_drop_locked(ros::DropReason reason);

  RosBridgeConfig config_;
  mutable std::mutex mutex_;  // the counters, the last fused state and odometry pose (DDS threads)
  ros::DropCounts drops_;
  RosInputCounts markings_in_, goalposts_in_, odometry_in_, initial_pose_in_;
  std::uint64_t poses_out_ = 0, status_out_ = 0, tf_out_ = 0, vision_ignored_ = 0;
  std::uint64_t next_frame_id_ = 1;
  std::optional<msg::FusedState> last_fused_;
  std::optional<Pose2> odom_pose_;  ///< the robot in odom_frame, from the last nav_msgs/Odometry

  dds::HealthReporter health_;
  dds::Writer<ros::PoseWithCovarianceStamped, geometry_msgs::msg::dds_::PoseWithCovarianceStamped_PubSubType>
      pose_;
  dds::Writer<ros::DiagnosticArray, diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType> status_;
  std::optional<dds::Writer<ros::TFMessage, tf2_msgs::msg::dds_::TFMessage_PubSubType>> tf_;
  dds::Writer<msg::Control, msg::ControlPubSubType> control_;
  dds::Writer<msg::Detections, msg::DetectionsPubSubType> detections_;
  dds::Writer<msg::Odometry, msg::OdometryPubSubType> odometry_;
  // Readers last: destroyed first, so no callback runs into a half-destroyed node.
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused_;
  dds::Reader<ros::PoseWithCovarianceStamped, geometry_msgs::msg::dds_::PoseWithCovarianceStamped_PubSubType>
      initial_pose_reader_;
  dds::Reader<ros::MarkingArray, soccer_vision_3d_msgs::msg::dds_::MarkingArray_PubSubType> markings_;
  dds::Reader<ros::GoalpostArray, soccer_vision_3d_msgs::msg::dds_::GoalpostArray_PubSubType> goalposts_;
  dds::Reader<ros::OdometryMsg, nav_msgs::msg::dds_::Odometry_PubSubType> odometry_reader_;
};

}  // namespace ilm
