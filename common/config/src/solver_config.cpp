#include "ilm/config/solver_config.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "ilm/config/localizer_config.hpp"
#include "solver_keys.hpp"
#include "yaml_reader.hpp"

namespace ilm {
namespace {

using config_detail::Bound;
using config_detail::read_integer;
using config_detail::read_number;
using config_detail::YamlMap;

/// Largest frame the solver may be configured for (its scratch memory is sized from this).
constexpr long long kMaxObservationsLimit = 4096;
constexpr long long kIntMax = std::numeric_limits<int>::max();

template <typename E>
struct Spelling {
  std::string_view name;
  E value;
};

constexpr std::array<Spelling<Association>, 2> kAssociations = {{
    {"optimal", Association::OptimalAssignment},
    {"nearest_neighbour", Association::NearestNeighbour},
}};
constexpr std::array<Spelling<MatchingMode>, 3> kMatchingModes = {{
    {"separate", MatchingMode::Separate},
    {"identical", MatchingMode::Identical},
    {"both", MatchingMode::Both},
}};
constexpr std::array<Spelling<AssignmentMethod>, 2> kAssignmentMethods = {{
    {"jv", AssignmentMethod::JonkerVolgenantCrouse},
    {"hungarian", AssignmentMethod::Hungarian},
}};
constexpr std::array<Spelling<PoseEstimator>, 2> kEstimators = {{
    {"kabsch", PoseEstimator::Kabsch},
    {"dlt", PoseEstimator::Dlt},
}};

const std::vector<std::string> kTopKeys = {"association",
                                           "matching",
                                           "assignment",
                                           "estimator",
                                           "max_iterations",
                                           "convergence_epsilon",
                                           "max_match_distance",
                                           "unmatched_cost",
                                           "min_landmarks",
                                           "max_observations",
                                           "duplicate_radius",
                                           "max_observation_distance",
                                           "max_mean_error",
                                           "min_sigma",
                                           "covariance_weighting",
                                           "min_point_sigma",
                                           "outliers",
                                           "global",
                                           "tracker",
                                           "ekf",
                                           "fusion",
                                           "amcl"};  // the last five: localizer_config.cpp
const std::vector<std::string> kOutlierKeys = {
    "enabled",          "mean_error_threshold", "max_residual", "min_landmarks_exclusive",
    "inlier_threshold", "ransac_iterations",    "seed"};

template <typename E, std::size_t N>
std::string_view spelling_of(const std::array<Spelling<E>, N>& spellings, E value) {
  for (const Spelling<E>& spelling : spellings) {
    if (spelling.value == value) return spelling.name;
  }
  return "(invalid)";
}

template <typename E, std::size_t N>
void read_enum(const YamlMap& map, const std::string& key, const std::array<Spelling<E>, N>& spellings,
               E& out) {
  if (!map.has(key)) return;
  const std::string text = map.text(key);
  std::string valid;
  for (const Spelling<E>& spelling : spellings) {
    if (spelling.name == text) {
      out = spelling.value;
      return;
    }
    valid += (valid.empty() ? "" : ", ") + std::string(spelling.name);
  }
  map.fail(key, "unknown value '" + text + "', expected one of " + valid);
}

void read_outliers(const YamlMap& map, OutlierConfig& out) {
  map.reject_unknown_keys(kOutlierKeys);
  if (map.has("enabled")) out.enabled = map.boolean("enabled");
  read_number(map, "mean_error_threshold", 0.0, Bound::AtLeast, out.mean_error_threshold);
  read_number(map, "max_residual", 0.0, Bound::AtLeast, out.max_residual);
  // RANSAC draws 3-pair subsets, so it needs at least 3 matches: more than 2.
  read_integer(map, "min_landmarks_exclusive", 2, kMaxObservationsLimit, out.min_landmarks_exclusive);
  read_number(map, "inlier_threshold", 0.0, Bound::Above, out.inlier_threshold);
  read_integer(map, "ransac_iterations", 1, kIntMax, out.ransac_iterations);
  read_integer(map, "seed", 0, std::numeric_limits<std::uint32_t>::max(), out.seed);
}

}  // namespace

namespace config_detail {

void read_solver_keys(const YamlMap& map, IlmConfig& out) {
  map.reject_unknown_keys(kTopKeys);
  read_enum(map, "association", kAssociations, out.association);
  read_enum(map, "matching", kMatchingModes, out.matching);
  read_enum(map, "assignment", kAssignmentMethods, out.assignment);
  read_enum(map, "estimator", kEstimators, out.estimator);
  read_integer(map, "max_iterations", 1, kIntMax, out.max_iterations);
  read_number(map, "convergence_epsilon", 0.0, Bound::AtLeast, out.convergence_epsilon);
  read_number(map, "max_match_distance", 0.0, Bound::AtLeast, out.max_match_distance);
  read_number(map, "unmatched_cost", 0.0, Bound::AtLeast, out.unmatched_cost);
  read_integer(map, "min_landmarks", 1, kMaxObservationsLimit, out.min_landmarks);
  read_integer(map, "max_observations", 1, kMaxObservationsLimit, out.max_observations);
  read_number(map, "duplicate_radius", 0.0, Bound::AtLeast, out.duplicate_radius);
  read_number(map, "max_observation_distance", 0.0, Bound::Above, out.max_observation_distance);
  read_number(map, "max_mean_error", 0.0, Bound::Above, out.max_mean_error);
  read_number(map, "min_sigma", 0.0, Bound::Above, out.min_sigma);
  if (map.has("covariance_weighting")) out.covariance_weighting = map.boolean("covariance_weighting");
  read_number(map, "min_point_sigma", 0.0, Bound::Above, out.min_point_sigma);
  if (map.has("outliers")) read_outliers(map.map("outliers"), out.outliers);
}

/// Checks between keys, blamed on the key the file sets (min_landmarks when it sets both).
void check_solver_consistency(const YamlMap& map, const IlmConfig& config) {
  if (config.min_landmarks > config.max_observations) {
    const std::string key = map.has("min_landmarks") ? "min_landmarks" : "max_observations";
    map.fail(key, "min_landmarks (" + std::to_string(config.min_landmarks) + ") exceeds max_observations (" +
                      std::to_string(config.max_observations) + "): no frame could ever be solved");
  }
}

}  // namespace config_detail

IlmConfig load_solver_config(const std::string& path) {
  return load_localizer_config(path).solver;
}

std::string_view to_yaml(Association value) {
  return spelling_of(kAssociations, value);
}
std::string_view to_yaml(MatchingMode value) {
  return spelling_of(kMatchingModes, value);
}
std::string_view to_yaml(AssignmentMethod value) {
  return spelling_of(kAssignmentMethods, value);
}
std::string_view to_yaml(PoseEstimator value) {
  return spelling_of(kEstimators, value);
}

}  // namespace ilm
