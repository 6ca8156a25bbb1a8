#pragma once
// The rule both solvers (ilm-solver's guess, ilm-amcl's restart) apply to a `fused_state` before
// using it: localized, finite and sharp, and later, current, by the limits of the tracker's config
// (TrackerConfig::prior_max_age and the sigmas; tracker.hpp says why). Fusion publishes at 100 Hz,
// so only a stopped fusion falls far behind.

#include <Eigen/Core>
#include <optional>

#include "ilm/core/model/pose2.hpp"
#include "ilm/core/tracking/tracker.hpp"
#include "ilm_msgs/ilm_msgs.h"

namespace ilm::dds {

struct FusedPrior {
  Pose2 pose;                                                ///< T_world_body
  double t = 0.0;                                            ///< [s] its stamp
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< of (x, y, theta), the tracker's gate
  double max_age = 0.3;                                      ///< [s] TrackerConfig::prior_max_age

  /// True while the prior is current for a frame stamped `frame_t`.
  bool current_at(double frame_t) const { return frame_t - t <= max_age; }
};

/// The state as a prior, or nullopt when it is not localized, not finite or not sharp by
/// `limits` (prior_max_position_sigma, prior_max_heading_sigma; its max_age from prior_max_age).
std::optional<FusedPrior> usable_prior(const msg::FusedState& state, const TrackerConfig& limits);

}  // namespace ilm::dds
