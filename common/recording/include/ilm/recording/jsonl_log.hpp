#pragma once
// The JSON-lines log format shared by ilm-localize, the sample-log generator and (later) the
// monitor's recordings. One record per line:
//   {"t": 12.34, "landmarks": [{"type": "L", "x": 2.1, "y": -0.4, "confidence": 0.9}, ...],
//    "ground_truth": {"x": .., "y": .., "theta": ..}}                      <- a frame (truth optional)
//   {"t": 12.35, "odometry": {"v_forward": .., "v_side": .., "yaw_rate": ..}}  <- an odometry sample
// x, y in metres in the robot body frame (x forward, y left); theta in radians. Lines of any other
// shape (for example other recorded topics) are ignored; blank lines too.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ilm/core/estimation/solve_result.hpp"
#include "ilm/core/fusion/pose_ekf.hpp"
#include "ilm/core/model/landmark.hpp"

namespace ilm::recording {

struct FrameRecord {
  double t = 0.0;  ///< [s] observation time
  std::vector<Observation> landmarks;
  std::optional<Pose2> ground_truth;
};

struct OdometryRecord {
  double t = 0.0;  ///< [s]
  Odometry odometry;
};

struct Record {
  enum class Kind { Frame, Odometry, Ignored } kind = Kind::Ignored;
  FrameRecord frame;
  OdometryRecord odometry;
};

/// Parses one line. Returns the reason when the line is malformed (the caller reports the line
/// number), nullopt on success.
std::optional<std::string> parse_line(const std::string& line, Record& out);

nlohmann::json to_json(const FrameRecord& frame);
nlohmann::json to_json(const OdometryRecord& odometry);
nlohmann::json to_json(const Pose2& pose);

}  // namespace ilm::recording
