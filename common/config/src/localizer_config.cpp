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

void read_global(const YamlMap& map, GlobalConfig& out) {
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
  map.reject_unknown_keys({"lost_after_rejections", "max_speed", "max_turn_rate", "jump_margin", "max_jump",
                           "heading_margin", "relocalize_anywhere", "relocalization_confirmations",
                           "heading_hypotheses", "confident_min_inliers", "confident_max_mean_error"});
  read_integer(map, "lost_after_rejections", 1, kIntMax, out.lost_after_rejections);
  read_number(map, "max_speed", 0.0, Bound::Above, out.max_speed);
  read_number(map, "max_turn_rate", 0.0, Bound::Above, out.max_turn_rate);
  read_number(map, "jump_margin", 0.0, Bound::AtLeast, out.jump_margin);
  read_number(map, "max_jump", 0.0, Bound::Above, out.max_jump);
  read_number(map, "heading_margin", 0.0, Bound::AtLeast, out.heading_margin);
  if (map.has("relocalize_anywhere")) out.relocalize_anywhere = map.boolean("relocalize_anywhere");
  read_integer(map, "relocalization_confirmations", 1, 1000, out.relocalization_confirmations);
  read_integer(map, "heading_hypotheses", 0, 360, out.heading_hypotheses);
  read_integer(map, "confident_min_inliers", 3, 4096, out.confident_min_inliers);
  read_number(map, "confident_max_mean_error", 0.0, Bound::Above, out.confident_max_mean_error);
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

}  // namespace

LocalizerConfig load_localizer_config(const std::string& path) {
  const YamlMap root(config_detail::load_yaml_file(path), path, "");
  LocalizerConfig config;
  config_detail::read_solver_keys(root, config.solver);
  config_detail::check_solver_consistency(root, config.solver);
  if (root.has("global")) read_global(root.map("global"), config.tracker.global);
  if (root.has("tracker")) read_tracker(root.map("tracker"), config.tracker);
  if (root.has("ekf")) read_ekf(root.map("ekf"), config.ekf);
  return config;
}

}  // namespace ilm
