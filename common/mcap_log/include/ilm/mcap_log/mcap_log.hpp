#pragma once
// An MCAP recording read as the records of a JSON-lines log (ilm/recording/jsonl_log.hpp), so that
// ilm-localize and ilm-perception --replay take it as they take log.jsonl.
//
// What becomes what, by the channel's schema (message encoding "cdr"):
//   ilm::msg::Landmarks         -> frames (body frame: perception's output, what log.jsonl holds)
//   ilm::msg::Detections        -> frames (only without a Landmarks channel: ilm-sim's camera sits
//                                  at the body origin, as ilm-log-player assumes too)
//   ilm::msg::CameraDetections  -> camera frames (pixels; projected by the caller's FrameProjector)
//   ilm::msg::Odometry          -> odometry
//   ilm::msg::GroundTruth       -> each frame's ground truth: the newest truth at or before its stamp
//                                  (as the monitor pairs them), within 0.1 s
// and a ROS 2 bag's (ilm_ros's conversions, common/ros):
//   soccer_vision_3d_msgs/msg/MarkingArray, GoalpostArray -> frames (body frame, base_footprint):
//                                  intersections with 2/3/4 rays are L/T/X, goal posts their
//                                  box's ground point; the two arrays of one stamp are one frame
//   nav_msgs/msg/Odometry       -> odometry (the twist: body-frame velocities)
// Records come in the file's log-time order (when the recorder got them), as the monitor writes
// log.jsonl. Our types carry a robot_id: one robot is read (McapLogOptions::robot_id, else the
// robot of the first frame); the other robots' messages are counted and left out.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ilm/recording/jsonl_log.hpp"

namespace ilm::mcap_log {

struct McapLogOptions {
  /// The channels whose messages are the frames (topics); empty: chosen by schema as above.
  std::vector<std::string> topics;
  /// The robot to read; empty: the robot of the first frame.
  std::string robot_id;
};

struct McapLog {
  std::vector<recording::Record> records;  ///< frames, camera frames and odometry, in log-time order
  std::string robot_id;                    ///< the robot read ("" for a ROS bag: one robot's)
  std::vector<std::string> frame_topics;   ///< the channels the frames came from
  std::map<std::string, long> used;        ///< messages turned into records (or truth), by topic
  long malformed = 0;                      ///< messages that did not decode, or with non-finite values
  long other_robots = 0;                   ///< messages of another robot, left out
  long truth_samples = 0;                  ///< ground truth samples of the robot
  long ros_dropped = 0;                    ///< ROS vision items refused by ilm_ros (wrong frame, ...)
  std::optional<std::string> truncation;   ///< the file was cut short here (the reader's words)
};

/// Reads `path`. Throws std::runtime_error naming the file when it cannot be read (mcap::FormatError
/// for a malformed file), when a topic of `options.topics` is not in it or holds no frames, or when
/// it holds no channel of frames at all.
McapLog read_mcap_log(const std::string& path, const McapLogOptions& options = {});

}  // namespace ilm::mcap_log
