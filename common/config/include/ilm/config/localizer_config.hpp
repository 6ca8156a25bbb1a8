#pragma once
// Everything that configures the localizer, from one YAML file (config/localizer/ilm.yaml): the
// solver's keys at the top level, and the sections `global:` (global localization), `tracker:`
// (frame-to-frame tracking and the lost state) and `ekf:` (odometry fusion). Every key is optional;
// unknown keys and out-of-range values throw ConfigError naming the file and the key.

#include <string>

#include "ilm/config/config_error.hpp"
#include "ilm/core/ilm_config.hpp"
#include "ilm/core/pose_ekf.hpp"
#include "ilm/core/tracker.hpp"

namespace ilm {

struct LocalizerConfig {
  IlmConfig solver;
  TrackerConfig tracker;  ///< includes tracker.global
  EkfConfig ekf;
};

LocalizerConfig load_localizer_config(const std::string& path);

}  // namespace ilm
