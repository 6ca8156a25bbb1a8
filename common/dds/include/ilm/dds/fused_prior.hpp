#pragma once
// The rule both solvers (ilm-solver's guess, ilm-amcl's restart) apply to a `fused_state` before
// using it: localized, finite and sharp, and later, current. ILM converges to the matching nearest
// its guess, so a vague state (a restarted fusion bridging its outage, a long odometry-only stretch)
// taken as certain would make the solver confirm it; the tracker's own pose, kept up to date by the
// frames themselves, is the better guess then. Likewise a stale one: fusion publishes at 100 Hz,
// so only a stopped fusion falls far behind.

#include <Eigen/Core>
#include <optional>

#include "ilm/core/pose2.hpp"
#include "ilm_msgs/ilm_msgs.h"

namespace ilm::dds {

struct FusedPrior {
  Pose2 pose;                                                ///< T_world_body
  double t = 0.0;                                            ///< [s] its stamp
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< of (x, y, theta), the tracker's gate

  static constexpr double kMaxAge = 0.3;            ///< [s] against the frame's stamp
  static constexpr double kMaxPositionSigma = 0.5;  ///< [m]
  static constexpr double kMaxHeadingSigma = 0.5;   ///< [rad]

  /// True while the prior is current for a frame stamped `frame_t`.
  bool current_at(double frame_t) const { return frame_t - t <= kMaxAge; }
};

/// The state as a prior, or nullopt when it is not localized, not finite or not sharp.
std::optional<FusedPrior> usable_prior(const msg::FusedState& state);

}  // namespace ilm::dds
