#include "ilm/config/sim_config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "yaml_reader.hpp"

namespace ilm {
namespace {

using config_detail::YamlMap;

/// The IDL's bound on robot_id (string<32> in idl/ilm_msgs.idl).
constexpr std::size_t kMaxRobotIdLength = 32;
/// The detections sequence holds 256; keep spurious ones well below that.
constexpr double kMaxFalsePositives = 64.0;
constexpr double kMaxRate = 1000.0;

const std::vector<std::string> kKeys = {"robot_id",
                                        "field",
                                        "shape",
                                        "speed",
                                        "turn_rate",
                                        "standing_time",
                                        "start_x_fraction",
                                        "laps",
                                        "duration",
                                        "frame_rate",
                                        "odometry_rate",
                                        "odometry_noise",
                                        "seed",
                                        "noise",
                                        "misclassification",
                                        "false_positives",
                                        "miss_rate",
                                        "range",
                                        "min_range",
                                        "fov",
                                        "camera_mode",
                                        "robot",
                                        "head_yaw_amplitude",
                                        "head_scan_frequency",
                                        "gait_frequency",
                                        "sway_roll",
                                        "sway_pitch",
                                        "tilt_error_time",
                                        "game_script"};

std::string number_text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

/// Checks one value; `what` is e.g. "> 0" or "in [0, 1]".
void require(bool ok, const std::string& origin, const std::string& key, const std::string& what,
             double value) {
  if (!ok) throw ConfigError(origin, key, "must be " + what + ", got " + number_text(value));
}

void read_double(const YamlMap& map, const std::string& key, double& out) {
  if (map.has(key)) out = map.number(key);
}

}  // namespace

const std::vector<std::string>& sim_trajectory_shapes() {
  static const std::vector<std::string> shapes = {"rectangle", "c", "x", "zigzag", "random_walk"};
  return shapes;
}

void validate_sim_config(const SimConfig& c, const std::string& origin) {
  if (c.robot_id.empty() || c.robot_id.size() > kMaxRobotIdLength)
    throw ConfigError(
        origin, "robot_id",
        "must have 1 to " + std::to_string(kMaxRobotIdLength) + " characters, got '" + c.robot_id + "'");
  const auto& shapes = sim_trajectory_shapes();
  if (std::find(shapes.begin(), shapes.end(), c.shape) == shapes.end()) {
    std::string valid;
    for (const auto& s : shapes) valid += (valid.empty() ? "" : ", ") + s;
    throw ConfigError(origin, "shape", "unknown value '" + c.shape + "', expected one of " + valid);
  }
  require(c.speed > 0.0, origin, "speed", "> 0", c.speed);
  require(c.turn_rate > 0.0, origin, "turn_rate", "> 0", c.turn_rate);
  require(c.standing_time >= 0.0, origin, "standing_time", ">= 0", c.standing_time);
  require(c.start_x_fraction >= 0.0 && c.start_x_fraction <= 1.0, origin, "start_x_fraction", "in [0, 1]",
          c.start_x_fraction);
  require(c.laps >= 0.0, origin, "laps", ">= 0", c.laps);
  require(c.duration >= 0.0, origin, "duration", ">= 0", c.duration);
  require(c.frame_rate > 0.0 && c.frame_rate <= kMaxRate, origin, "frame_rate", "in (0, 1000]", c.frame_rate);
  require(c.odometry_rate > 0.0 && c.odometry_rate <= kMaxRate, origin, "odometry_rate", "in (0, 1000]",
          c.odometry_rate);
  require(c.odometry_noise >= 0.0, origin, "odometry_noise", ">= 0", c.odometry_noise);
  require(c.noise >= 0.0, origin, "noise", ">= 0", c.noise);
  require(c.misclassification >= 0.0 && c.misclassification <= 1.0, origin, "misclassification", "in [0, 1]",
          c.misclassification);
  require(c.false_positives >= 0.0 && c.false_positives <= kMaxFalsePositives, origin, "false_positives",
          "in [0, 64]", c.false_positives);
  require(c.miss_rate >= 0.0 && c.miss_rate <= 1.0, origin, "miss_rate", "in [0, 1]", c.miss_rate);
  require(c.min_range >= 0.0, origin, "min_range", ">= 0", c.min_range);
  require(c.range > c.min_range, origin, "range", "> min_range (" + number_text(c.min_range) + ")", c.range);
  require(c.fov > 0.0 && c.fov <= 360.0, origin, "fov", "in (0, 360]", c.fov);
  if (c.camera_mode && c.robot.empty())
    throw ConfigError(origin, "robot", "camera_mode needs a robot file (config/robot/*.yaml)");
  require(c.head_yaw_amplitude >= 0.0 && c.head_yaw_amplitude <= 120.0, origin, "head_yaw_amplitude",
          "in [0, 120]", c.head_yaw_amplitude);
  require(c.head_scan_frequency >= 0.0 && c.head_scan_frequency <= 5.0, origin, "head_scan_frequency",
          "in [0, 5]", c.head_scan_frequency);
  require(c.gait_frequency >= 0.0 && c.gait_frequency <= 10.0, origin, "gait_frequency", "in [0, 10]",
          c.gait_frequency);
  require(c.sway_roll >= 0.0 && c.sway_roll <= 20.0, origin, "sway_roll", "in [0, 20]", c.sway_roll);
  require(c.sway_pitch >= 0.0 && c.sway_pitch <= 20.0, origin, "sway_pitch", "in [0, 20]", c.sway_pitch);
  require(c.tilt_error_time > 0.0, origin, "tilt_error_time", "> 0", c.tilt_error_time);
}

SimConfig load_sim_config(const std::string& path) {
  const YamlMap map(config_detail::load_yaml_file(path), path, "");
  map.reject_unknown_keys(kKeys);
  SimConfig c;
  if (map.has("robot_id")) c.robot_id = map.text("robot_id");
  // A relative path is relative to the sim file's directory.
  const auto path_key = [&](const std::string& key, std::string& out) {
    if (!map.has(key)) return;
    namespace fs = std::filesystem;
    const fs::path value = map.text(key);
    out = value.is_absolute() ? value.string()
                              : (fs::path(path).parent_path() / value).lexically_normal().string();
  };
  path_key("field", c.field);
  path_key("robot", c.robot);
  path_key("game_script", c.game_script);
  if (map.has("camera_mode")) c.camera_mode = map.boolean("camera_mode");
  read_double(map, "head_yaw_amplitude", c.head_yaw_amplitude);
  read_double(map, "head_scan_frequency", c.head_scan_frequency);
  read_double(map, "gait_frequency", c.gait_frequency);
  read_double(map, "sway_roll", c.sway_roll);
  read_double(map, "sway_pitch", c.sway_pitch);
  read_double(map, "tilt_error_time", c.tilt_error_time);
  if (map.has("shape")) c.shape = map.text("shape");
  read_double(map, "speed", c.speed);
  read_double(map, "turn_rate", c.turn_rate);
  read_double(map, "standing_time", c.standing_time);
  read_double(map, "start_x_fraction", c.start_x_fraction);
  read_double(map, "laps", c.laps);
  read_double(map, "duration", c.duration);
  read_double(map, "frame_rate", c.frame_rate);
  read_double(map, "odometry_rate", c.odometry_rate);
  read_double(map, "odometry_noise", c.odometry_noise);
  config_detail::read_integer(map, "seed", 0, std::numeric_limits<std::uint32_t>::max(), c.seed);
  read_double(map, "noise", c.noise);
  read_double(map, "misclassification", c.misclassification);
  read_double(map, "false_positives", c.false_positives);
  read_double(map, "miss_rate", c.miss_rate);
  read_double(map, "range", c.range);
  read_double(map, "min_range", c.min_range);
  read_double(map, "fov", c.fov);
  try {
    validate_sim_config(c, path);
  } catch (const ConfigError& e) {
    // Blame the key where the file sets it, with its line and column.
    if (map.has(e.key())) map.fail(e.key(), e.reason());
    if (e.key() == "robot" && map.has("camera_mode")) map.fail("camera_mode", e.reason());
    // range > min_range failing on the default range: name the key the file does set.
    if (e.key() == "range" && map.has("min_range"))
      map.fail("min_range",
               "must be below range (" + number_text(c.range) + "), got " + number_text(c.min_range));
    throw;
  }
  return c;
}

}  // namespace ilm
