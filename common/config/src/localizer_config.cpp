#include "ilm/config/localizer_config.hpp"

#include <limits>

#include "solver_keys.hpp"
#include "yaml_reader.hpp"

namespace ilm {
namespace {

using config_detail::Bound;
using config_detail::read_integer;
using config_detail::read_number;
using config_detail::YamlMap;

constexpr long long kIntMax = std::numeric_limits<int>::max();

/// A list of numbers, each checked to lie in [min, max].
void read_number_list(const YamlMap& map, const std::string& key, double min, double max,
                      std::vector<double>& out) {
  if (!map.has(key)) return;
  const YAML::Node list = map.value(key);
  if (!list.IsSequence() || list.size() == 0)
    map.fail(key, "expected a non-empty list of numbers, got " + config_detail::describe(list));
  std::vector<double> values;
  for (std::size_t i = 0; i < list.size(); ++i) {
    double value = 0.0;
    if (!list[i].IsScalar() || !YAML::convert<double>::decode(list[i], value) ||
        !(value >= min && value <= max))
      map.fail(key, "element " + std::to_string(i) + " must be a number in [" + std::to_string(min) + ", " +
                        std::to_string(max) + "]");
    values.push_back(value);
  }
  out = values;
}

void read_global(const YamlMap& map, GlobalLocalizerConfig& out) {
  map.reject_unknown_keys({"min_landmarks_exclusive", "max_mean_error", "start_x_fractions",
                           "start_heading_offsets", "start_max_x", "grid_spacing", "grid_headings",
                           "grid_max_iterations", "ambiguity_margin", "distinct_distance",
                           "distinct_heading"});
  read_integer(map, "min_landmarks_exclusive", 2, 4096, out.min_landmarks_exclusive);
  read_number(map, "max_mean_error", 0.0, Bound::Above, out.max_mean_error);
  read_number_list(map, "start_x_fractions", 0.0, 1.0, out.start_x_fractions);
  read_number_list(map, "start_heading_offsets", -M_PI, M_PI, out.start_heading_offsets);
  if (map.has("start_max_x")) out.start_max_x = map.number("start_max_x");
  read_number(map, "grid_spacing", 0.1, Bound::AtLeast, out.grid_spacing);
  read_integer(map, "grid_headings", 1, 360, out.grid_headings);
  read_integer(map, "grid_max_iterations", 1, kIntMax, out.grid_max_iterations);
  read_number(map, "ambiguity_margin", 0.0, Bound::AtLeast, out.ambiguity_margin);
  read_number(map, "distinct_distance", 0.0, Bound::AtLeast, out.distinct_distance);
  read_number(map, "distinct_heading", 0.0, Bound::AtLeast, out.distinct_heading);
}

void read_tracker(const YamlMap& map, TrackerConfig& out) {
  map.reject_unknown_keys({"enabled",
                           "detection_noise",
                           "residual_noise_factor",
                           "residual_floor",
                           "lost_after_rejections",
                           "max_speed",
                           "max_turn_rate",
                           "jump_margin",
                           "max_jump",
                           "heading_margin",
                           "prior_gate",
                           "prior_max_age",
                           "prior_max_position_sigma",
                           "prior_max_heading_sigma",
                           "relocalize_anywhere",
                           "relocalization_confirmations",
                           "relocalization_min_landmarks_without_odometry",
                           "heading_hypotheses",
                           "search_headings_after_gap",
                           "confident_min_inliers",
                           "confident_max_mean_error",
                           "teammate_clearance",
                           "single_landmark"});
  if (map.has("enabled")) out.enabled = map.boolean("enabled");
  read_number(map, "detection_noise", 0.0, Bound::AtLeast, out.detection_noise);
  read_number(map, "residual_noise_factor", 0.0, Bound::Above, out.residual_noise_factor);
  read_number(map, "residual_floor", 0.0, Bound::AtLeast, out.residual_floor);
  read_integer(map, "lost_after_rejections", 1, kIntMax, out.lost_after_rejections);
  read_number(map, "max_speed", 0.0, Bound::Above, out.max_speed);
  read_number(map, "max_turn_rate", 0.0, Bound::Above, out.max_turn_rate);
  read_number(map, "jump_margin", 0.0, Bound::AtLeast, out.jump_margin);
  read_number(map, "max_jump", 0.0, Bound::Above, out.max_jump);
  read_number(map, "heading_margin", 0.0, Bound::AtLeast, out.heading_margin);
  read_number(map, "prior_gate", 0.0, Bound::AtLeast, out.prior_gate);
  read_number(map, "prior_max_age", 0.0, Bound::Above, out.prior_max_age);
  read_number(map, "prior_max_position_sigma", 0.0, Bound::Above, out.prior_max_position_sigma);
  read_number(map, "prior_max_heading_sigma", 0.0, Bound::Above, out.prior_max_heading_sigma);
  if (map.has("relocalize_anywhere")) out.relocalize_anywhere = map.boolean("relocalize_anywhere");
  read_integer(map, "relocalization_confirmations", 1, 1000, out.relocalization_confirmations);
  read_integer(map, "relocalization_min_landmarks_without_odometry", -1, 4096,
               out.relocalization_min_landmarks_without_odometry);
  read_integer(map, "heading_hypotheses", 0, 360, out.heading_hypotheses);
  read_number(map, "search_headings_after_gap", 0.0, Bound::AtLeast, out.search_headings_after_gap);
  read_integer(map, "confident_min_inliers", 3, 4096, out.confident_min_inliers);
  read_number(map, "confident_max_mean_error", 0.0, Bound::Above, out.confident_max_mean_error);
  read_number(map, "teammate_clearance", 0.0, Bound::AtLeast, out.teammate_clearance);
  if (map.has("single_landmark")) {
    const YamlMap single = map.map("single_landmark");
    single.reject_unknown_keys({"gate", "separation", "heading_sigma"});
    read_number(single, "gate", 0.0, Bound::AtLeast, out.single_landmark.gate);
    read_number(single, "separation", 0.0, Bound::AtLeast, out.single_landmark.separation);
    read_number(single, "heading_sigma", 0.0, Bound::Above, out.single_landmark.heading_sigma);
  }
}

void read_ekf(const YamlMap& map, EkfConfig& out) {
  map.reject_unknown_keys({"position_noise_density", "heading_noise_density", "mahalanobis_gate",
                           "reset_after_rejections", "max_prediction_step"});
  read_number(map, "position_noise_density", 0.0, Bound::Above, out.position_noise_density);
  read_number(map, "heading_noise_density", 0.0, Bound::Above, out.heading_noise_density);
  read_number(map, "mahalanobis_gate", 0.0, Bound::AtLeast, out.mahalanobis_gate);
  read_integer(map, "reset_after_rejections", 0, kIntMax, out.reset_after_rejections);
  read_number(map, "max_prediction_step", 0.0, Bound::Above, out.max_prediction_step);
}

void read_amcl_motion(const YamlMap& map, AmclMotionNoise& out) {
  map.reject_unknown_keys({"translation_per_metre", "rotation_per_radian", "rotation_per_metre",
                           "translation_per_second", "rotation_per_second"});
  read_number(map, "translation_per_metre", 0.0, Bound::AtLeast, out.translation_per_metre);
  read_number(map, "rotation_per_radian", 0.0, Bound::AtLeast, out.rotation_per_radian);
  read_number(map, "rotation_per_metre", 0.0, Bound::AtLeast, out.rotation_per_metre);
  read_number(map, "translation_per_second", 0.0, Bound::AtLeast, out.translation_per_second);
  read_number(map, "rotation_per_second", 0.0, Bound::AtLeast, out.rotation_per_second);
}

/// fusion.particle: ParticleFusionConfig. Types and lower bounds per key, then check() for the rest.
void read_particle(const YamlMap& map, ParticleFusionConfig& out) {
  map.reject_unknown_keys({"particles", "seed", "position_noise_density", "heading_noise_density",
                           "max_prediction_step", "resample_threshold", "mahalanobis_gate",
                           "reset_after_rejections"});
  read_integer(map, "particles", 2, 100000, out.particles);
  read_integer(map, "seed", 0, std::numeric_limits<std::uint32_t>::max(), out.seed);
  read_number(map, "position_noise_density", 0.0, Bound::Above, out.position_noise_density);
  read_number(map, "heading_noise_density", 0.0, Bound::Above, out.heading_noise_density);
  read_number(map, "max_prediction_step", 0.0, Bound::Above, out.max_prediction_step);
  read_number(map, "resample_threshold", 0.0, Bound::Above, out.resample_threshold);
  read_number(map, "mahalanobis_gate", 0.0, Bound::AtLeast, out.mahalanobis_gate);
  read_integer(map, "reset_after_rejections", 0, kIntMax, out.reset_after_rejections);
  if (const auto problem = out.check()) {
    if (map.has(problem->first)) map.fail(problem->first, problem->second);
    throw ConfigError(map.file(), map.key_path(problem->first), problem->second);
  }
}

/// fusion: which filter fuses odometry with the pose estimates (paper, "Filtering").
void read_fusion(const YamlMap& map, FusionSelection& out) {
  map.reject_unknown_keys({"filter", "particle", "odometry_timeout", "max_speed", "max_turn_rate"});
  if (map.has("filter")) {
    const std::string name = map.text("filter");
    const auto filter = fusion_filter_from_string(name);
    if (!filter) map.fail("filter", "must be ekf or particle, got '" + name + "'");
    out.filter = *filter;
  }
  if (map.has("particle")) read_particle(map.map("particle"), out.particle);
  read_number(map, "odometry_timeout", 0.0, Bound::Above, out.odometry_timeout);
  read_number(map, "max_speed", 0.0, Bound::AtLeast, out.max_speed);
  read_number(map, "max_turn_rate", 0.0, Bound::AtLeast, out.max_turn_rate);
}

/// The aMCL baseline (Probabilistic Robotics Table 8.3; paper, "Field Test"). Types and lower
/// bounds are checked per key; AmclConfig::check() then finds upper bounds and relations between
/// keys, reported under the same dotted key.
void read_amcl(const YamlMap& map, AmclConfig& out) {
  map.reject_unknown_keys({"particles", "seed", "motion", "measurement_sigma", "likelihood_floor",
                           "resample_threshold", "alpha_slow", "alpha_fast", "field_margin",
                           "initial_position_sigma", "initial_heading_sigma", "cluster_cell_size",
                           "cluster_heading_bins", "significant_cluster_weight", "converged_cluster_weight"});
  read_integer(map, "particles", 1, 100000, out.particles);
  read_integer(map, "seed", 0, std::numeric_limits<std::uint32_t>::max(), out.seed);
  if (map.has("motion")) read_amcl_motion(map.map("motion"), out.motion);
  read_number(map, "measurement_sigma", 0.0, Bound::Above, out.measurement_sigma);
  read_number(map, "likelihood_floor", 0.0, Bound::Above, out.likelihood_floor);
  read_number(map, "resample_threshold", 0.0, Bound::Above, out.resample_threshold);
  read_number(map, "alpha_slow", 0.0, Bound::Above, out.alpha_slow);
  read_number(map, "alpha_fast", 0.0, Bound::Above, out.alpha_fast);
  read_number(map, "field_margin", 0.0, Bound::AtLeast, out.field_margin);
  read_number(map, "initial_position_sigma", 0.0, Bound::AtLeast, out.initial_position_sigma);
  read_number(map, "initial_heading_sigma", 0.0, Bound::AtLeast, out.initial_heading_sigma);
  read_number(map, "cluster_cell_size", 0.01, Bound::Above, out.cluster_cell_size);
  read_integer(map, "cluster_heading_bins", 1, 360, out.cluster_heading_bins);
  read_number(map, "significant_cluster_weight", 0.0, Bound::Above, out.significant_cluster_weight);
  read_number(map, "converged_cluster_weight", 0.0, Bound::Above, out.converged_cluster_weight);
  // A nested field ("motion.x") or one the file leaves at its default has no node to point at.
  if (const auto problem = out.check()) {
    if (problem->first.find('.') == std::string::npos && map.has(problem->first))
      map.fail(problem->first, problem->second);
    throw ConfigError(map.file(), map.key_path(problem->first), problem->second);
  }
}

}  // namespace

LocalizerConfig load_localizer_config(const std::string& path) {
  const YamlMap root(config_detail::load_yaml_file(path), path, "");
  LocalizerConfig config;
  config_detail::read_solver_keys(root, config.solver);
  config_detail::check_solver_consistency(root, config.solver);
  if (root.has("global")) read_global(root.map("global"), config.tracker.global);
  if (root.has("tracker")) read_tracker(root.map("tracker"), config.tracker);
  if (root.has("ekf")) read_ekf(root.map("ekf"), config.ekf);
  if (root.has("fusion")) read_fusion(root.map("fusion"), config.fusion);
  if (root.has("amcl")) read_amcl(root.map("amcl"), config.amcl);
  return config;
}

PoseFusionConfig pose_fusion_config(const LocalizerConfig& config, const FusionHistoryConfig& history) {
  PoseFusionConfig out;
  out.filter = config.fusion.filter;
  out.ekf = config.ekf;
  out.particle = config.fusion.particle;
  out.history = history;
  out.history.odometry_timeout = config.fusion.odometry_timeout;
  out.history.gap_max_speed = config.fusion.max_speed;
  out.history.gap_max_turn_rate = config.fusion.max_turn_rate;
  return out;
}

std::unique_ptr<PoseFusion> make_pose_fusion(const LocalizerConfig& config,
                                             const FusionHistoryConfig& history) {
  return make_pose_fusion(pose_fusion_config(config, history));
}

}  // namespace ilm
