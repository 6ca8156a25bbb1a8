#include "ilm/dds/mcap_recorder.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>
#include <spdlog/spdlog.h>

#include <map>

#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/team.hpp"
#include "ilm/ros/names.hpp"
#include "ilm/ros/pose.hpp"
#include "ilm/ros/schemas.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "ilm_msgs/ilm_msgs_idl.hpp"
#include "ilm_ros_msgs/ilm_ros_msgsPubSubTypes.h"

namespace ilm::dds {
namespace {

std::uint64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
  const std::int64_t ns = t.to_ns();
  return ns > 0 ? static_cast<std::uint64_t>(ns) : 0;
}

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

}  // namespace

McapRecorder::McapRecorder(Participant& participant, const std::string& path, const std::string& team)
    : path_(path), writer_(path) {
  // A topic this participant may not read (DDS-Security permissions that do not grant it) is left
  // out with a warning: the recording holds the rest.
  record<msg::Detections, msg::DetectionsPubSubType>(participant, "detections", "ilm::msg::Detections");
  record<msg::CameraDetections, msg::CameraDetectionsPubSubType>(participant, "camera_detections",
                                                                 "ilm::msg::CameraDetections");
  record<msg::Landmarks, msg::LandmarksPubSubType>(participant, "landmarks", "ilm::msg::Landmarks");
  record<msg::Odometry, msg::OdometryPubSubType>(participant, "odometry", "ilm::msg::Odometry");
  record<msg::PoseEstimate, msg::PoseEstimatePubSubType>(participant, "pose_estimate",
                                                         "ilm::msg::PoseEstimate");
  record<msg::FusedState, msg::FusedStatePubSubType>(participant, "fused_state", "ilm::msg::FusedState",
                                                     ros_pose_channel());
  record<msg::GroundTruth, msg::GroundTruthPubSubType>(participant, "sim/ground_truth",
                                                       "ilm::msg::GroundTruth");
  record<msg::Health, msg::HealthPubSubType>(participant, "health", "ilm::msg::Health");
  record<msg::Control, msg::ControlPubSubType>(participant, "control", "ilm::msg::Control");
  record<msg::GameState, msg::GameStatePubSubType>(participant, "game_state", "ilm::msg::GameState");
  if (!team.empty())
    record<msg::TeamPose, msg::TeamPosePubSubType>(participant, kTeamPoseTopic, "ilm::msg::TeamPose", {},
                                                   team_partition(team));
  // The ROS 2 side of a bridge (or of a team's own ROS nodes) in the default namespace. /ilm/pose
  // is not among them: it is made from fused_state above, bridge or not.
  record_ros<ros::DiagnosticArray, diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType>(
      participant, "/ilm/status", "diagnostic_msgs/msg/DiagnosticArray");
  record_ros<ros::TFMessage, tf2_msgs::msg::dds_::TFMessage_PubSubType>(participant, "/tf",
                                                                        "tf2_msgs/msg/TFMessage");
  record_ros<ros::PoseWithCovarianceStamped, geometry_msgs::msg::dds_::PoseWithCovarianceStamped_PubSubType>(
      participant, "/initialpose", "geometry_msgs/msg/PoseWithCovarianceStamped");
  record_ros<ros::MarkingArray, soccer_vision_3d_msgs::msg::dds_::MarkingArray_PubSubType>(
      participant, "/vision/markings", "soccer_vision_3d_msgs/msg/MarkingArray");
  record_ros<ros::GoalpostArray, soccer_vision_3d_msgs::msg::dds_::GoalpostArray_PubSubType>(
      participant, "/vision/goalposts", "soccer_vision_3d_msgs/msg/GoalpostArray");
  record_ros<ros::OdometryMsg, nav_msgs::msg::dds_::Odometry_PubSubType>(participant, "/odom",
                                                                         "nav_msgs/msg/Odometry");
}

McapRecorder::~McapRecorder() {
  try {
    close();
  } catch (...) {  // a destructor cannot report: close() does
  }
}

McapRecorder::Also<msg::FusedState> McapRecorder::ros_pose_channel() {
  // The ROS view (profile ros2's encodings): /ilm/pose as ilm-ros-bridge publishes it, so that a
  // ROS tool (Foxglove's 3D panel, a team's bag scripts) reads the robot's pose without our IDL.
  const char* type = "geometry_msgs/msg/PoseWithCovarianceStamped";
  std::uint16_t channel = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::uint16_t schema = writer_.add_schema(type, "ros2msg", std::string(ros::ros2msg_schema(type)));
    channel = writer_.add_channel(schema, "/ilm/pose", "cdr", {{"from", "fused_state"}, {"frame_id", "map"}});
  }
  auto sequence = std::make_shared<std::uint32_t>(0);
  auto support = std::make_shared<geometry_msgs::msg::dds_::PoseWithCovarianceStamped_PubSubType>();
  // Under mutex_. Only localized states: PoseWithCovarianceStamped cannot say "no pose yet".
  return [this, channel, sequence, support](const msg::FusedState& s, std::uint64_t received,
                                            std::uint64_t published) {
    if (!s.localized()) return;
    ros::Time stamp;
    stamp.sec(s.stamp().sec());
    stamp.nanosec(s.stamp().nanosec());
    ros::PoseWithCovarianceStamped pose =
        ros::to_pose_with_covariance(from_msg(s.pose()), covariance_from_msg(s.covariance()), stamp, "map");
    eprosima::fastrtps::rtps::SerializedPayload_t payload(support->getSerializedSizeProvider(&pose)());
    if (!support->serialize(&pose, &payload)) return;
    writer_.write(channel, ++*sequence, received, published, payload.data, payload.length);
    ++recorded_;
  };
}

template <class T, class PubSubType>
void McapRecorder::record(Participant& participant, const std::string& topic, const std::string& type_name,
                          Also<T> also, const std::string& partition) {
  std::uint16_t channel = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::uint16_t schema = writer_.add_schema(type_name, "omgidl", msg::kIlmMsgsIdl);
    std::map<std::string, std::string> metadata{{"dds_topic", topic}};
    if (!partition.empty()) metadata["dds_partition"] = partition;
    channel = writer_.add_channel(schema, topic, "cdr", metadata);
  }
  ReaderOptions options;
  options.partition = partition;
  read_into<T, PubSubType>(participant, channel, topic, options, std::move(also));
}

template <class T, class PubSubType>
void McapRecorder::record_ros(Participant& participant, const std::string& ros_topic,
                              const std::string& ros_type) {
  const std::string dds_topic = ros::dds_topic(ros_topic);
  std::uint16_t channel = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::uint16_t schema =
        writer_.add_schema(ros_type, "ros2msg", std::string(ros::ros2msg_schema(ros_type)));
    channel = writer_.add_channel(schema, ros_topic, "cdr", {{"dds_topic", dds_topic}});
  }
  ReaderOptions options;
  options.profile = "ros" + ros_topic;  // config/dds/topics.xml: ros/ilm/status, ...
  options.depth = 10;                   // every sample of a burst, as ROS's default keeps 10
  read_into<T, PubSubType>(participant, channel, dds_topic, options, {});
}

template <class T, class PubSubType>
void McapRecorder::read_into(Participant& participant, std::uint16_t channel, const std::string& topic,
                             const ReaderOptions& options, Also<T> also) {
  auto sequence = std::make_shared<std::uint32_t>(0);
  // One type support per channel, made once: its callbacks run on one reader thread at a time.
  auto type = std::make_shared<PubSubType>();
  try {
    readers_.push_back(std::make_shared<Reader<T, PubSubType>>(
        participant, topic,
        [this, channel, sequence, type, also](const T& sample, const fdds::SampleInfo& info) {
          // serialize() and the size provider take a non-const pointer but only read the sample.
          void* data = const_cast<T*>(&sample);
          eprosima::fastrtps::rtps::SerializedPayload_t payload(type->getSerializedSizeProvider(data)());
          if (!type->serialize(data, &payload)) return;
          const std::uint64_t received = now_ns();
          std::lock_guard<std::mutex> lock(mutex_);
          if (closed_) return;
          writer_.write(channel, ++*sequence, received, to_ns(info.source_timestamp), payload.data,
                        payload.length);
          ++recorded_;
          if (also) also(sample, received, to_ns(info.source_timestamp));
        },
        options));
  } catch (const std::exception& e) {
    spdlog::warn("{}: not recording '{}': {}", path_, topic, e.what());
  }
}

void McapRecorder::close() {
  readers_.clear();  // no callback after this
  std::lock_guard<std::mutex> lock(mutex_);
  if (closed_) return;
  closed_ = true;
  writer_.close();
}

}  // namespace ilm::dds
