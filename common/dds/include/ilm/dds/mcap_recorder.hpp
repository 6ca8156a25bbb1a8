#pragma once
// Records every topic of the service set (docs/topics-and-qos.md) into an MCAP file as it is on
// the wire: each sample's CDR bytes with the encapsulation header (channel message encoding "cdr")
// under an "omgidl" schema that is the whole of idl/ilm_msgs.idl, named by the type's full IDL name
// (ilm::msg::FusedState), which is what Foxglove and @foxglove/omgidl-serialization decode with.
// Log time: when the sample arrived here; publish time: the writer's source timestamp.
// The ROS view beside them (MCAP profile ros2's encodings: schema "ros2msg", the .msg text of
// idl/ros; message "cdr"): /ilm/pose, geometry_msgs/msg/PoseWithCovarianceStamped of every localized
// fused_state (frame map, the state's stamp, ilm_ros's conversion, as ilm-ros-bridge publishes it),
// and the other ROS 2 topics of the default namespace as they are on the wire when a bridge or a
// ROS node publishes them (docs/ros.md): /ilm/status, /tf, /initialpose, /vision/markings,
// /vision/goalposts and /odom (a channel each, empty when nothing publishes it).
//
// With a team, team/pose of every robot of that team too, read in the team's partition
// (team_<team>, ilm/dds/team.hpp), the channel's metadata naming it.
//
// The readers use each topic's own reader profile (config/dds/topics.xml), so the recording holds
// what a subscriber of the system gets: pose_estimate's EXCLUSIVE ownership gives the primary
// solver's estimates only; best-effort topics can miss samples under load, as any reader does.

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "ilm/dds/participant.hpp"
#include "ilm/mcap/mcap_writer.hpp"
#include "ilm_msgs/ilm_msgs.h"

namespace ilm::dds {

struct ReaderOptions;  // ilm/dds/endpoints.hpp

class McapRecorder {
 public:
  /// Starts recording into `path` (created or truncated); throws std::runtime_error naming it.
  /// `team` non-empty: team/pose of that team as well (std::invalid_argument for a name
  /// valid_team_name() refuses).
  McapRecorder(Participant& participant, const std::string& path, const std::string& team = "");
  ~McapRecorder();
  McapRecorder(const McapRecorder&) = delete;
  McapRecorder& operator=(const McapRecorder&) = delete;

  /// Stops the readers and writes the file's summary. Throws std::runtime_error when the file
  /// could not be written whole. A second call does nothing.
  void close();
  unsigned long long recorded() const { return recorded_; }
  const std::string& path() const { return path_; }

 private:
  /// Called with each recorded sample, its log and publish times, under mutex_: a second channel of it.
  template <class T>
  using Also = std::function<void(const T&, std::uint64_t, std::uint64_t)>;
  template <class T, class PubSubType>
  void record(Participant& participant, const std::string& topic, const std::string& type_name,
              Also<T> also = {}, const std::string& partition = "");
  /// ROS 2 topic `ros_topic` ("/ilm/status": DDS topic rt/ilm/status, QoS profile ros/ilm/status)
  /// of `ros_type` ("diagnostic_msgs/msg/DiagnosticArray"), as it is on the wire.
  template <class T, class PubSubType>
  void record_ros(Participant& participant, const std::string& ros_topic, const std::string& ros_type);
  /// The reader of one channel: each sample's CDR bytes as they are, then `also`.
  template <class T, class PubSubType>
  void read_into(Participant& participant, std::uint16_t channel, const std::string& dds_topic,
                 const ReaderOptions& options, Also<T> also);
  Also<msg::FusedState> ros_pose_channel();

  std::string path_;
  std::mutex mutex_;  // the writer: samples arrive on each reader's own Fast DDS thread
  mcap::Writer writer_;
  bool closed_ = false;
  std::atomic<unsigned long long> recorded_{0};
  std::vector<std::shared_ptr<void>> readers_;  // last: deleted first, so no callback outlives the writer
};

}  // namespace ilm::dds
