#pragma once
// Localizer files (config/localizer/*.yaml) -> IlmConfig.
//
// Keys are the IlmConfig members, every one optional (absent = the struct default):
//   association: optimal | nearest_neighbour      matching: separate | identical | both
//   assignment:  jv | hungarian                   estimator: kabsch | dlt
//   max_iterations, convergence_epsilon, max_match_distance, unmatched_cost, min_landmarks,
//   max_observations, duplicate_radius, max_observation_distance, max_mean_error, min_sigma,
//   covariance_weighting, min_point_sigma,
//   outliers: {enabled, mean_error_threshold, min_landmarks_exclusive, inlier_threshold,
//              ransac_iterations, seed}
// An unknown key, a value of the wrong type, an out-of-range value or an unknown enum spelling
// throws ilm::ConfigError naming the file, the dotted key (`outliers.seed`) and the reason.

#include <string>
#include <string_view>

#include "ilm/config/config_error.hpp"
#include "ilm/core/estimation/ilm_config.hpp"

namespace ilm {

/// Reads and validates a localizer file. An empty file gives the defaults.
IlmConfig load_solver_config(const std::string& path);

/// The YAML spellings of the enums (the inverse of what load_solver_config accepts).
std::string_view to_yaml(Association value);
std::string_view to_yaml(MatchingMode value);
std::string_view to_yaml(AssignmentMethod value);
std::string_view to_yaml(PoseEstimator value);

}  // namespace ilm
