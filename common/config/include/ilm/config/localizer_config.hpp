#pragma once
// Everything that configures the localizer, from one YAML file (config/localizer/ilm.yaml): the
// solver's keys at the top level, and the sections `global:` (global localization), `tracker:`
// (frame-to-frame tracking and the lost state), `ekf:` (odometry fusion), `fusion:` (which fusion
// filter, EKF or particle filter, and the particle filter's settings) and `amcl:` (the augmented
// Monte Carlo localization baseline, ilm-localize --solver amcl). Every key is optional;
// unknown keys and out-of-range values throw ConfigError naming the file and the key.

#include <memory>
#include <string>

#include "ilm/config/config_error.hpp"
#include "ilm/core/amcl/amcl.hpp"
#include "ilm/core/estimation/ilm_config.hpp"
#include "ilm/core/fusion/pose_ekf.hpp"
#include "ilm/core/fusion/pose_fusion_factory.hpp"
#include "ilm/core/tracking/tracker.hpp"

namespace ilm {

/// The `fusion:` section: the filter that fuses odometry with the solvers' pose estimates.
struct FusionSelection {
  FusionFilter filter = FusionFilter::Ekf;  ///< `ekf` (settings in the ekf: section) or `particle`
  ParticleFusionConfig particle;            ///< fusion.particle
  /// While no odometry comes: fusion.odometry_timeout [s], fusion.max_speed [m/s] and
  /// fusion.max_turn_rate [rad/s] (FusionHistoryConfig's odometry_timeout, gap_max_speed,
  /// gap_max_turn_rate; the fusion service's health says degraded after the timeout).
  double odometry_timeout = FusionHistoryConfig{}.odometry_timeout;
  double max_speed = FusionHistoryConfig{}.gap_max_speed;
  double max_turn_rate = FusionHistoryConfig{}.gap_max_turn_rate;
};

struct LocalizerConfig {
  IlmConfig solver;
  TrackerConfig tracker;  ///< includes tracker.global
  EkfConfig ekf;
  FusionSelection fusion;
  AmclConfig amcl;  ///< the aMCL baseline (Probabilistic Robotics Table 8.3)
};

LocalizerConfig load_localizer_config(const std::string& path);

/// The core's fusion config of `config` with the history window `history` (the process's own
/// setting: how late its estimates arrive); the odometry timeout and motion bounds are the config's.
PoseFusionConfig pose_fusion_config(const LocalizerConfig& config, const FusionHistoryConfig& history = {});
/// The fusion filter `config` selects: EkfFusion or ParticleFusion.
std::unique_ptr<PoseFusion> make_pose_fusion(const LocalizerConfig& config,
                                             const FusionHistoryConfig& history = {});

}  // namespace ilm
