#include <cmath>
#include <stdexcept>

#include "ilm/core/amcl/amcl.hpp"

namespace ilm {
namespace {

using Problem = std::optional<std::pair<std::string, std::string>>;

bool finite_at_least(double value, double min) {
  return std::isfinite(value) && value >= min;
}
bool finite_above(double value, double min) {
  return std::isfinite(value) && value > min;
}

Problem check_motion(const AmclMotionNoise& m) {
  const std::pair<const char*, double> fields[] = {
      {"motion.translation_per_metre", m.translation_per_metre},
      {"motion.rotation_per_radian", m.rotation_per_radian},
      {"motion.rotation_per_metre", m.rotation_per_metre},
      {"motion.translation_per_second", m.translation_per_second},
      {"motion.rotation_per_second", m.rotation_per_second}};
  for (const auto& [name, value] : fields)
    if (!finite_at_least(value, 0.0)) return std::make_pair(std::string(name), std::string("must be >= 0"));
  return std::nullopt;
}

}  // namespace

std::optional<std::pair<std::string, std::string>> AmclConfig::check() const {
  const auto fail = [](const char* field, const char* reason) {
    return std::make_optional(std::make_pair(std::string(field), std::string(reason)));
  };
  if (particles < 1 || particles > 100000) return fail("particles", "must be in [1, 100000]");
  if (auto problem = check_motion(motion)) return problem;
  if (!finite_above(measurement_sigma, 0.0)) return fail("measurement_sigma", "must be > 0");
  if (!(finite_above(likelihood_floor, 0.0) && likelihood_floor <= 1.0))
    return fail("likelihood_floor", "must be in (0, 1] (0 would let one outlier zero a particle)");
  if (!(finite_above(resample_threshold, 0.0) && resample_threshold <= 1.0))
    return fail("resample_threshold", "must be in (0, 1]");
  if (!(finite_above(alpha_slow, 0.0) && alpha_slow <= 1.0)) return fail("alpha_slow", "must be in (0, 1]");
  if (!(finite_above(alpha_fast, 0.0) && alpha_fast <= 1.0)) return fail("alpha_fast", "must be in (0, 1]");
  if (!(alpha_slow < alpha_fast))
    return fail("alpha_slow", "must be less than alpha_fast (Table 8.3: 0 < alpha_slow << alpha_fast)");
  if (!finite_at_least(field_margin, 0.0)) return fail("field_margin", "must be >= 0");
  if (!finite_at_least(initial_position_sigma, 0.0)) return fail("initial_position_sigma", "must be >= 0");
  if (!finite_at_least(initial_heading_sigma, 0.0)) return fail("initial_heading_sigma", "must be >= 0");
  if (!finite_above(cluster_cell_size, 0.01)) return fail("cluster_cell_size", "must be > 0.01 m");
  if (cluster_heading_bins < 1 || cluster_heading_bins > 360)
    return fail("cluster_heading_bins", "must be in [1, 360]");
  if (!(finite_above(significant_cluster_weight, 0.0) && significant_cluster_weight <= 0.5))
    return fail("significant_cluster_weight", "must be in (0, 0.5] (two clusters must be able to reach it)");
  if (!(finite_above(converged_cluster_weight, 0.0) && converged_cluster_weight <= 1.0))
    return fail("converged_cluster_weight", "must be in (0, 1]");
  return std::nullopt;
}

void AmclConfig::validate() const {
  if (const auto problem = check())
    throw std::invalid_argument("AmclConfig." + problem->first + " " + problem->second);
}

std::string_view to_string(AmclStatus status) {
  switch (status) {
    case AmclStatus::Ok:
      return "ok";
    case AmclStatus::Ambiguous:
      return "ambiguous";
    case AmclStatus::Uncertain:
      return "uncertain";
    case AmclStatus::InvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

}  // namespace ilm
