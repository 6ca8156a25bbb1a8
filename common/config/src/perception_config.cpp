#include "ilm/config/perception_config.hpp"

#include <cmath>

#include "yaml_reader.hpp"

namespace ilm {
namespace {

using config_detail::Bound;
using config_detail::read_number;
using config_detail::YamlMap;

/// Reads `key` when present; outside [min, max] throws naming the key.
void read_bounded(const YamlMap& map, const std::string& key, double min, double max, double& out) {
  if (!map.has(key)) return;
  const double value = map.number(key);
  if (value < min || value > max)
    map.fail(key, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " +
                      map.value(key).Scalar());
  out = value;
}

void read_camera(const YamlMap& map, double max_abs_coordinate, Pose2& out) {
  map.reject_unknown_keys({"x", "y", "yaw"});
  // A camera further from the body origin than any plausible detection is a typo, not a robot.
  read_bounded(map, "x", -max_abs_coordinate, max_abs_coordinate, out.x);
  read_bounded(map, "y", -max_abs_coordinate, max_abs_coordinate, out.y);
  read_bounded(map, "yaw", -M_PI, M_PI, out.theta);
}

}  // namespace

PerceptionConfig load_perception_config(const std::string& path) {
  const YamlMap root(config_detail::load_yaml_file(path), path, "");
  root.reject_unknown_keys(
      {"camera", "min_confidence", "min_range", "max_range", "max_abs_coordinate", "max_age"});
  PerceptionConfig config;
  DetectionFilterConfig& f = config.filter;
  read_bounded(root, "min_confidence", 0.0, 1.0, f.min_confidence);
  read_number(root, "min_range", 0.0, Bound::AtLeast, f.min_range);
  read_number(root, "max_range", 0.0, Bound::Above, f.max_range);
  if (!(f.max_range > f.min_range))
    root.fail(root.has("max_range") ? "max_range" : "min_range", "max_range (" + std::to_string(f.max_range) +
                                                                     ") must be greater than min_range (" +
                                                                     std::to_string(f.min_range) + ")");
  read_number(root, "max_abs_coordinate", 0.0, Bound::Above, f.max_abs_coordinate);
  read_number(root, "max_age", 0.0, Bound::Above, f.max_age);
  if (root.has("camera")) read_camera(root.map("camera"), f.max_abs_coordinate, f.T_body_camera);
  return config;
}

}  // namespace ilm
