#include "ilm/mcap_log/mcap_log.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <stdexcept>

#include "ilm/dds/camera_convert.hpp"
#include "ilm/dds/cdr.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/mcap/mcap_reader.hpp"
#include "ilm/ros/odometry.hpp"
#include "ilm/ros/stamp.hpp"
#include "ilm/ros/vision.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "ilm_ros_msgs/ilm_ros_msgsPubSubTypes.h"

namespace ilm::mcap_log {
namespace {

/// What a channel's messages become.
enum class Kind {
  Landmarks,
  Detections,
  CameraDetections,
  Odometry,
  GroundTruth,
  RosMarkings,
  RosGoalposts,
  RosOdometry,
  Other
};

Kind kind_of(const mcap::Reader& reader, const mcap::Channel& channel) {
  const mcap::Schema* schema = reader.schema_of(channel);
  if (!schema || channel.message_encoding != "cdr") return Kind::Other;
  static const std::map<std::string, Kind> kinds = {
      {"ilm::msg::Landmarks", Kind::Landmarks},
      {"ilm::msg::Detections", Kind::Detections},
      {"ilm::msg::CameraDetections", Kind::CameraDetections},
      {"ilm::msg::Odometry", Kind::Odometry},
      {"ilm::msg::GroundTruth", Kind::GroundTruth},
      // ROS 2 (rosbag2 and our own recorder name them
      // pkg/msg/Name; older tools pkg/Name)
      {"soccer_vision_3d_msgs/msg/MarkingArray", Kind::RosMarkings},
      {"soccer_vision_3d_msgs/MarkingArray", Kind::RosMarkings},
      {"soccer_vision_3d_msgs/msg/GoalpostArray", Kind::RosGoalposts},
      {"soccer_vision_3d_msgs/GoalpostArray", Kind::RosGoalposts},
      {"nav_msgs/msg/Odometry", Kind::RosOdometry},
      {"nav_msgs/Odometry", Kind::RosOdometry}};
  const auto it = kinds.find(schema->name);
  return it == kinds.end() ? Kind::Other : it->second;
}

bool is_frame(Kind kind) {
  return kind == Kind::Landmarks || kind == Kind::Detections || kind == Kind::CameraDetections ||
         kind == Kind::RosMarkings || kind == Kind::RosGoalposts;
}

bool is_ros(Kind kind) {
  return kind == Kind::RosMarkings || kind == Kind::RosGoalposts || kind == Kind::RosOdometry;
}

double seconds_of(const ros::Time& t) {
  return static_cast<double>(t.sec()) + 1e-9 * static_cast<double>(t.nanosec());
}

/// A message's CDR bytes as a sample of T; false when they do not decode (ilm/dds/cdr.hpp).
template <class T, class PubSubType>
bool decode(const mcap::MessageView& m, T& out) {
  return dds::decode_cdr<T, PubSubType>(m.data, m.size, out);
}

bool finite(const std::vector<Observation>& landmarks) {
  return std::all_of(landmarks.begin(), landmarks.end(), [](const Observation& o) {
    return std::isfinite(o.p_body.x()) && std::isfinite(o.p_body.y()) && std::isfinite(o.confidence);
  });
}

/// The frames' observations of a `detections` sample (false for an unknown landmark type).
bool observations_of(const msg::Detections& s, std::vector<Observation>& out) {
  out.clear();
  for (const msg::LandmarkDetection& d : s.items()) {
    const auto type = dds::from_msg(d.type());
    if (!type) return false;
    out.push_back(dds::observation_of(d, *type));
  }
  return true;
}

constexpr double kTruthTolerance = 0.1;  // [s] a frame further from its truth gets none

}  // namespace

McapLog read_mcap_log(const std::string& path, const McapLogOptions& options) {
  const mcap::Reader reader(path);
  McapLog log;
  log.truncation = reader.truncation();

  // The frame channels: the ones asked for, or by schema.
  std::map<std::uint16_t, Kind> kinds;
  for (const auto& [id, channel] : reader.channels()) kinds[id] = kind_of(reader, channel);
  std::map<std::uint16_t, long> counts;
  for (const mcap::MessageView& m : reader.messages()) ++counts[m.channel_id];
  std::set<std::uint16_t> frame_channels;
  if (!options.topics.empty()) {
    for (const std::string& topic : options.topics) {
      bool found = false;
      for (const auto& [id, channel] : reader.channels()) {
        if (channel.topic != topic) continue;
        if (!is_frame(kinds[id]))
          throw std::runtime_error(path + ": --topic " + topic + ": its schema (" +
                                   (reader.schema_of(channel) ? reader.schema_of(channel)->name : "none") +
                                   ") holds no landmark frames");
        frame_channels.insert(id);
        found = true;
      }
      if (!found) throw std::runtime_error(path + ": --topic " + topic + ": no such channel in the file");
    }
  } else {
    // Perception's landmarks when they were recorded; the raw detections otherwise; a ROS 2 bag's
    // markings and goal posts.
    const std::vector<std::vector<Kind>> preferences = {{Kind::Landmarks},
                                                        {Kind::Detections, Kind::CameraDetections},
                                                        {Kind::RosMarkings, Kind::RosGoalposts}};
    for (const std::vector<Kind>& wanted : preferences) {
      for (const auto& [id, kind] : kinds)
        if (std::find(wanted.begin(), wanted.end(), kind) != wanted.end() && counts[id] > 0)
          frame_channels.insert(id);
      if (!frame_channels.empty()) break;
    }
    if (frame_channels.empty())
      throw std::runtime_error(path +
                               ": no channel of landmark frames with messages (ilm::msg::Landmarks, "
                               "Detections or CameraDetections; soccer_vision_3d_msgs/msg/MarkingArray or "
                               "GoalpostArray)");
  }
  for (const std::uint16_t id : frame_channels) log.frame_topics.push_back(reader.channels().at(id).topic);

  // The robot: the one asked for, or the first frame's.
  log.robot_id = options.robot_id;
  const auto robot_of_frame = [&](const mcap::MessageView& m) -> std::optional<std::string> {
    const auto robot = [&](auto sample, auto decoder) -> std::optional<std::string> {
      if (!decoder(m, sample)) return std::nullopt;
      return sample.robot_id().to_string();
    };
    switch (kinds[m.channel_id]) {
      case Kind::RosMarkings:
      case Kind::RosGoalposts:
        return std::nullopt;  // ROS messages name no robot: a bag is one robot's
      case Kind::CameraDetections:
        return robot(msg::CameraDetections{}, decode<msg::CameraDetections, msg::CameraDetectionsPubSubType>);
      case Kind::Landmarks:
        return robot(msg::Landmarks{}, decode<msg::Landmarks, msg::LandmarksPubSubType>);
      default:
        return robot(msg::Detections{}, decode<msg::Detections, msg::DetectionsPubSubType>);
    }
  };
  if (log.robot_id.empty())
    for (const mcap::MessageView& m : reader.messages())
      if (frame_channels.count(m.channel_id))
        if (const auto robot = robot_of_frame(m)) {
          log.robot_id = *robot;
          break;
        }

  // The robot's ground truth first: a frame takes the newest at or before its stamp.
  std::map<double, Pose2> truth;
  for (const mcap::MessageView& m : reader.messages()) {
    if (kinds[m.channel_id] != Kind::GroundTruth) continue;
    msg::GroundTruth s;
    if (!decode<msg::GroundTruth, msg::GroundTruthPubSubType>(m, s)) {
      ++log.malformed;
      continue;
    }
    if (s.robot_id().to_string() != log.robot_id) continue;
    truth[dds::to_seconds(s.stamp())] = dds::from_msg(s.pose());
    ++log.truth_samples;
    ++log.used[reader.channels().at(m.channel_id).topic];
  }
  const auto truth_at = [&](double t) -> std::optional<Pose2> {
    auto it = truth.upper_bound(t);
    if (it == truth.begin()) return std::nullopt;
    --it;
    if (t - it->first > kTruthTolerance) return std::nullopt;
    return it->second;
  };

  // A ROS vision publishes markings and goal posts of one image as two messages with the image's
  // stamp: one frame of ours.
  std::map<std::pair<std::int32_t, std::uint32_t>, std::size_t> ros_frame_at;  // stamp -> record
  const ros::VisionLimits vision_limits;
  const ros::OdometryLimits odometry_limits;
  const auto add_ros_frame = [&](const ros::Time& stamp, const ros::VisionConversion& c,
                                 const std::string& topic) {
    log.ros_dropped += c.dropped.total();
    ++log.used[topic];
    const auto key = std::make_pair(stamp.sec(), stamp.nanosec());
    if (const auto it = ros_frame_at.find(key); it != ros_frame_at.end()) {
      auto& landmarks = log.records[it->second].frame.landmarks;
      landmarks.insert(landmarks.end(), c.observations.begin(), c.observations.end());
      return;
    }
    recording::Record r;
    r.kind = recording::Record::Kind::Frame;
    r.frame.t = seconds_of(stamp);
    r.frame.landmarks = c.observations;
    r.frame.ground_truth = truth_at(r.frame.t);
    ros_frame_at[key] = log.records.size();
    log.records.push_back(std::move(r));
  };

  for (const mcap::MessageView& m : reader.messages()) {
    const Kind kind = kinds[m.channel_id];
    if (is_ros(kind)) {
      const std::string& topic = reader.channels().at(m.channel_id).topic;
      bool ok = false;
      if (kind == Kind::RosMarkings && frame_channels.count(m.channel_id)) {
        ros::MarkingArray s;
        ok = decode<ros::MarkingArray, soccer_vision_3d_msgs::msg::dds_::MarkingArray_PubSubType>(m, s) &&
             ros::is_valid(s.header().stamp());
        if (ok) add_ros_frame(s.header().stamp(), ros::from_ros(s, vision_limits), topic);
      } else if (kind == Kind::RosGoalposts && frame_channels.count(m.channel_id)) {
        ros::GoalpostArray s;
        ok = decode<ros::GoalpostArray, soccer_vision_3d_msgs::msg::dds_::GoalpostArray_PubSubType>(m, s) &&
             ros::is_valid(s.header().stamp());
        if (ok) add_ros_frame(s.header().stamp(), ros::from_ros(s, vision_limits), topic);
      } else if (kind == Kind::RosOdometry) {
        ros::OdometryMsg s;
        ok = decode<ros::OdometryMsg, nav_msgs::msg::dds_::Odometry_PubSubType>(m, s);
        const std::optional<Odometry> odometry = ok ? ros::from_ros(s, odometry_limits) : std::nullopt;
        ok = odometry.has_value();
        if (ok) {
          recording::Record r;
          r.kind = recording::Record::Kind::Odometry;
          r.odometry = {seconds_of(s.header().stamp()), *odometry};
          ++log.used[topic];
          log.records.push_back(std::move(r));
        }
      } else {
        continue;
      }
      if (!ok) ++log.malformed;
      continue;
    }
    const std::string& topic = reader.channels().at(m.channel_id).topic;
    recording::Record r;
    std::string robot;
    bool ok = false;
    if (frame_channels.count(m.channel_id) && kind == Kind::CameraDetections) {
      msg::CameraDetections s;
      ok = decode<msg::CameraDetections, msg::CameraDetectionsPubSubType>(m, s);
      if (ok) {
        robot = s.robot_id().to_string();
        r.kind = recording::Record::Kind::CameraFrame;
        r.camera_frame.t = dds::to_seconds(s.stamp());
        ok = !dds::from_msg(s, r.camera_frame.frame);
        r.camera_frame.ground_truth = truth_at(r.camera_frame.t);
      }
    } else if (frame_channels.count(m.channel_id) && kind == Kind::Landmarks) {
      msg::Landmarks s;
      ok = decode<msg::Landmarks, msg::LandmarksPubSubType>(m, s);
      if (ok) {
        robot = s.robot_id().to_string();
        r.kind = recording::Record::Kind::Frame;
        r.frame.t = dds::to_seconds(s.stamp());
        ok = dds::from_msg(s, r.frame.landmarks) && finite(r.frame.landmarks);
      }
    } else if (frame_channels.count(m.channel_id) && kind == Kind::Detections) {
      msg::Detections s;
      ok = decode<msg::Detections, msg::DetectionsPubSubType>(m, s);
      if (ok) {
        robot = s.robot_id().to_string();
        r.kind = recording::Record::Kind::Frame;
        r.frame.t = dds::to_seconds(s.stamp());
        ok = observations_of(s, r.frame.landmarks) && finite(r.frame.landmarks);
      }
    } else if (kind == Kind::Odometry) {
      msg::Odometry s;
      ok = decode<msg::Odometry, msg::OdometryPubSubType>(m, s);
      if (ok) {
        robot = s.robot_id().to_string();
        r.kind = recording::Record::Kind::Odometry;
        r.odometry = {dds::to_seconds(s.stamp()), dds::from_msg(s)};
        ok = std::isfinite(r.odometry.t) && r.odometry.odometry.is_finite();
      }
    } else {
      continue;  // other topics, and frame topics not chosen
    }
    if (!ok) {
      ++log.malformed;
      continue;
    }
    if (robot != log.robot_id) {
      ++log.other_robots;
      continue;
    }
    if (r.kind == recording::Record::Kind::Frame) r.frame.ground_truth = truth_at(r.frame.t);
    ++log.used[topic];
    log.records.push_back(std::move(r));
  }
  return log;
}

}  // namespace ilm::mcap_log
