#pragma once
// Everything that configures the localizer, from one YAML file (config/localizer/ilm.yaml): the
// solver's keys at the top level, and the sections `global:` (global localization), `tracker:`
// (frame-to-frame tracking and the lost state), `ekf:` (odometry fusion) and `amcl:` (the augmented
// Monte Carlo localization baseline, ilm-localize --solver amcl). Every key is optional;
// unknown keys and out-of-range values throw ConfigError naming the file and the key.

#include <string>

#include "ilm/config/config_error.hpp"
#include "ilm/core/amcl.hpp"
#include "ilm/core/ilm_config.hpp"
#include "ilm/core/pose_ekf.hpp"
#include "ilm/core/tracker.hpp"

namespace ilm {

struct LocalizerConfig {
  IlmConfig solver;
  TrackerConfig tracker;  ///< includes tracker.global
  EkfConfig ekf;
  AmclConfig amcl;  ///< the aMCL baseline (Probabilistic Robotics Table 8.3)
};

LocalizerConfig load_localizer_config(const std::string& path);

}  // namespace ilm
