#pragma once
// The JSON-lines log format shared by ilm-localize, the sample-log generator and (later) the
// monitor's recordings. One record per line:
//   {"t": 12.34, "landmarks": [{"type": "L", "x": 2.1, "y": -0.4, "confidence": 0.9}, ...],
//    "ground_truth": {"x": .., "y": .., "theta": ..}}                      <- a frame (truth optional)
//   {"t": 12.35, "odometry": {"v_forward": .., "v_side": .., "yaw_rate": ..}}  <- an odometry sample
//   {"t": 12.34, "camera": {"fx": .., "fy": .., "cx": .., "cy": .., "width": .., "height": ..,
//                          "distortion_model": "plumb_bob", "distortion": [k1, k2, p1, p2, k3]},
//    "camera_pose": {"x": .., "y": .., "z": .., "roll": .., "pitch": .., "yaw": ..},
//    "pixels": [{"type": "L", "u": 301.5, "v": 377.0, "confidence": 0.9}, ...],
//    "ground_truth": {..}}                                   <- a camera frame (docs/camera.md)
//   instead of "camera_pose": "head": {"yaw": .., "pitch": ..}, "torso": {"roll": .., "pitch": ..}
//   (the robot file's chain gives the camera pose); "camera" may be left out when a robot file
//   gives the intrinsics; "distortion_model" is plumb_bob (default) or equidistant ([k1..k4]).
// x, y in metres in the robot body frame (x forward, y left); theta in radians. Lines of any other
// shape (for example other recorded topics) are ignored; blank lines too.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ilm/camera/camera_frame.hpp"
#include "ilm/core/estimation/solve_result.hpp"
#include "ilm/core/fusion/pose_ekf.hpp"
#include "ilm/core/model/landmark.hpp"

namespace ilm::recording {

struct FrameRecord {
  double t = 0.0;  ///< [s] observation time
  std::vector<Observation> landmarks;
  std::optional<Pose2> ground_truth;
};

/// A camera frame: pixels to be projected (camera::FrameProjector) before localizing.
struct CameraFrameRecord {
  double t = 0.0;  ///< [s] image time
  camera::CameraFrame frame;
  std::optional<Pose2> ground_truth;
};

struct OdometryRecord {
  double t = 0.0;  ///< [s]
  Odometry odometry;
};

struct Record {
  enum class Kind { Frame, CameraFrame, Odometry, Ignored } kind = Kind::Ignored;
  FrameRecord frame;
  CameraFrameRecord camera_frame;
  OdometryRecord odometry;
};

/// Parses one line. Returns the reason when the line is malformed (the caller reports the line
/// number), nullopt on success.
std::optional<std::string> parse_line(const std::string& line, Record& out);

nlohmann::json to_json(const FrameRecord& frame);
nlohmann::json to_json(const OdometryRecord& odometry);
/// A camera frame as the record above: camera_pose when the frame has one, else head and torso.
nlohmann::json to_json(const CameraFrameRecord& frame);
nlohmann::json to_json(const Pose2& pose);

}  // namespace ilm::recording
