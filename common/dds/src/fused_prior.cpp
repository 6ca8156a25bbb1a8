#include "ilm/dds/fused_prior.hpp"

#include <cmath>

#include "ilm/dds/convert.hpp"

namespace ilm::dds {

std::optional<FusedPrior> usable_prior(const msg::FusedState& state) {
  const Pose2 pose = from_msg(state.pose());
  const double t = to_seconds(state.stamp());
  const auto& c = state.covariance();  // row-major 3x3
  const bool sharp = c[0] + c[4] <= 2.0 * FusedPrior::kMaxPositionSigma * FusedPrior::kMaxPositionSigma &&
                     c[8] <= FusedPrior::kMaxHeadingSigma * FusedPrior::kMaxHeadingSigma;
  if (!state.localized() || !sharp || !pose.is_finite() || !std::isfinite(t)) return std::nullopt;
  const Eigen::Matrix3d covariance = covariance_from_msg(c);
  if (!covariance.allFinite()) return std::nullopt;
  return FusedPrior{pose, t, covariance};
}

}  // namespace ilm::dds
