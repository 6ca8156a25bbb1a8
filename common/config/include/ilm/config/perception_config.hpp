#pragma once
// The perception adapter's file (config/services/perception.yaml) -> DetectionFilterConfig.
//
// Keys, every one optional (absent = the struct default):
//   camera: {x, y, yaw}   pose of the camera in the body frame [m, m, rad]
//   min_confidence, min_range, max_range, max_abs_coordinate, max_age
// An unknown key, a value of the wrong type or an out-of-range value throws ilm::ConfigError naming
// the file, the dotted key (`camera.yaw`) and the reason.

#include <string>

#include "ilm/config/config_error.hpp"
#include "ilm/core/tracking/detection_filter.hpp"

namespace ilm {

struct PerceptionConfig {
  DetectionFilterConfig filter;
};

/// Reads and validates a perception file. An empty file gives the defaults.
PerceptionConfig load_perception_config(const std::string& path);

}  // namespace ilm
