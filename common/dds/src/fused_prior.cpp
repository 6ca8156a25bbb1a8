#include "ilm/dds/fused_prior.hpp"

#include <cmath>

#include "ilm/dds/convert.hpp"

namespace ilm::dds {

std::optional<FusedPrior> usable_prior(const msg::FusedState& state, const TrackerConfig& limits) {
  const Pose2 pose = from_msg(state.pose());
  const double t = to_seconds(state.stamp());
  const auto& c = state.covariance();  // row-major 3x3
  const double position = limits.prior_max_position_sigma, heading = limits.prior_max_heading_sigma;
  const bool sharp = c[0] + c[4] <= 2.0 * position * position && c[8] <= heading * heading;
  if (!state.localized() || !sharp || !pose.is_finite() || !std::isfinite(t)) return std::nullopt;
  const Eigen::Matrix3d covariance = covariance_from_msg(c);
  if (!covariance.allFinite()) return std::nullopt;
  return FusedPrior{pose, t, covariance, limits.prior_max_age};
}

}  // namespace ilm::dds
