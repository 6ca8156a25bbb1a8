#include "ilm/config/robot_config.hpp"

#include <cmath>

#include "yaml_reader.hpp"

namespace ilm {
namespace {

using config_detail::Bound;
using config_detail::read_number;
using config_detail::YamlMap;

constexpr double kDegree = M_PI / 180.0;

/// A required key: a missing one names the key.
void require_key(const YamlMap& map, const std::string& key) {
  if (!map.has(key)) throw ConfigError(map.file(), map.key_path(key), "missing (required)");
}

/// `key` in degrees within [min, max] into `out` in radians, when present.
void read_degrees(const YamlMap& map, const std::string& key, double min, double max, double& out) {
  if (!map.has(key)) return;
  const double value = map.number(key);
  if (value < min || value > max)
    map.fail(key, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "] degrees, got " +
                      map.value(key).Scalar());
  out = value * kDegree;
}

/// {x, y, z} within +-limit metres: a longer offset is a typo (millimetres for metres), not a robot.
void read_offset(const YamlMap& parent, const std::string& key, double limit, Eigen::Vector3d& out) {
  require_key(parent, key);
  const YamlMap map = parent.map(key);
  map.reject_unknown_keys({"x", "y", "z"});
  for (int i = 0; i < 3; ++i) {
    const std::string axis(1, "xyz"[i]);
    require_key(map, axis);
    const double value = map.number(axis);
    if (std::abs(value) > limit)
      map.fail(axis, "must be within +-" + std::to_string(limit) + " m, got " + map.value(axis).Scalar());
    out[i] = value;
  }
}

void read_kinematics(const YamlMap& map, camera::RobotKinematics& k) {
  map.reject_unknown_keys({"torso_pivot_height", "neck_offset", "camera_offset", "camera_mount_pitch_deg"});
  require_key(map, "torso_pivot_height");
  read_number(map, "torso_pivot_height", 0.0, Bound::Above, k.torso_pivot_height);
  if (k.torso_pivot_height > 3.0)
    map.fail("torso_pivot_height", "must be at most 3 m, got " + map.value("torso_pivot_height").Scalar());
  read_offset(map, "neck_offset", 2.0, k.neck_offset);
  read_offset(map, "camera_offset", 0.5, k.camera_offset);
  read_degrees(map, "camera_mount_pitch_deg", -90.0, 90.0, k.camera_mount_pitch);
  if (!(k.neck_height() > 0.0))
    map.fail("neck_offset", "puts the neck at or below the ground (torso_pivot_height + neck_offset.z <= 0)");
}

void read_camera(const YamlMap& map, camera::Intrinsics& c) {
  map.reject_unknown_keys({"fx", "fy", "cx", "cy", "width", "height", "distortion_model", "distortion"});
  for (const char* key : {"fx", "fy", "cx", "cy", "width", "height"}) require_key(map, key);
  read_number(map, "fx", 0.0, Bound::Above, c.fx);
  read_number(map, "fy", 0.0, Bound::Above, c.fy);
  config_detail::read_integer(map, "width", 1, 16384, c.width);
  config_detail::read_integer(map, "height", 1, 16384, c.height);
  read_number(map, "cx", 0.0, Bound::AtLeast, c.cx);
  read_number(map, "cy", 0.0, Bound::AtLeast, c.cy);
  if (c.cx >= c.width) map.fail("cx", "must be inside the image (< width " + std::to_string(c.width) + ")");
  if (c.cy >= c.height)
    map.fail("cy", "must be inside the image (< height " + std::to_string(c.height) + ")");
  c.model = camera::DistortionModel::PlumbBob;
  if (map.has("distortion_model")) {
    const auto model = camera::distortion_model_from_string(map.text("distortion_model"));
    if (!model)
      map.fail("distortion_model",
               "unknown model '" + map.text("distortion_model") + "', expected plumb_bob or equidistant");
    c.model = *model;
  }
  c.distortion = {};
  if (map.has("distortion")) {
    const std::size_t size = c.model == camera::DistortionModel::PlumbBob ? 5 : 4;
    const std::vector<double> k = map.numbers("distortion", size);
    for (std::size_t i = 0; i < k.size(); ++i) c.distortion[i] = k[i];
  }
}

void read_errors(const YamlMap& map, camera::SensorErrors& e) {
  map.reject_unknown_keys(
      {"pixel_sigma", "imu_tilt_sigma_deg", "head_yaw_sigma_deg", "head_pitch_sigma_deg"});
  read_number(map, "pixel_sigma", 0.0, Bound::AtLeast, e.pixel_sigma);
  if (e.pixel_sigma > 50.0) map.fail("pixel_sigma", "must be at most 50 px");
  read_degrees(map, "imu_tilt_sigma_deg", 0.0, 10.0, e.imu_tilt_sigma);
  read_degrees(map, "head_yaw_sigma_deg", 0.0, 10.0, e.head_yaw_sigma);
  read_degrees(map, "head_pitch_sigma_deg", 0.0, 10.0, e.head_pitch_sigma);
}

}  // namespace

camera::ProjectionConfig RobotConfig::projection() const {
  camera::ProjectionConfig out;
  out.max_range = max_range;
  out.min_depression = min_depression;
  out.pixel_sigma = errors.pixel_sigma;
  out.pose_sigma = camera::camera_orientation_sigmas(errors);
  return out;
}

RobotConfig load_robot_config(const std::string& path) {
  const YamlMap root(config_detail::load_yaml_file(path), path, "");
  root.reject_unknown_keys({"name", "kinematics", "camera", "errors", "projection"});
  RobotConfig config;
  if (root.has("name")) config.name = root.text("name");
  require_key(root, "kinematics");
  read_kinematics(root.map("kinematics"), config.kinematics);
  require_key(root, "camera");
  read_camera(root.map("camera"), config.camera);
  if (root.has("errors")) read_errors(root.map("errors"), config.errors);
  if (root.has("projection")) {
    const YamlMap p = root.map("projection");
    p.reject_unknown_keys({"max_range", "min_depression_deg"});
    read_number(p, "max_range", 0.0, Bound::Above, config.max_range);
    if (config.max_range > 100.0) p.fail("max_range", "must be at most 100 m");
    read_degrees(p, "min_depression_deg", 0.0, 45.0, config.min_depression);
  }
  return config;
}

}  // namespace ilm
