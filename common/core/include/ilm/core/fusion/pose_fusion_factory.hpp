#pragma once
// The fusion filter chosen by configuration (paper, "Filtering": EKF or particle filter), built
// from the core's config structs; the YAML side is common/config's `fusion:` section.

#include <memory>
#include <optional>
#include <string_view>

#include "ilm/core/fusion/ekf_fusion.hpp"
#include "ilm/core/fusion/particle_fusion.hpp"
#include "ilm/core/fusion/pose_ekf.hpp"
#include "ilm/core/fusion/pose_fusion.hpp"

namespace ilm {

enum class FusionFilter {
  Ekf,       ///< EkfFusion: the EKF with a replayed history
  Particle,  ///< ParticleFusion: the particle filter with a replayed history
};

/// "ekf", "particle".
std::string_view to_string(FusionFilter filter);
std::optional<FusionFilter> fusion_filter_from_string(std::string_view name);

struct PoseFusionConfig {
  FusionFilter filter = FusionFilter::Ekf;
  EkfConfig ekf;                  ///< filter == Ekf
  ParticleFusionConfig particle;  ///< filter == Particle
  FusionHistoryConfig history;    ///< both: the window of late estimates and the odometry checks
};

/// Throws std::invalid_argument for an invalid particle config (while configuring only).
std::unique_ptr<PoseFusion> make_pose_fusion(const PoseFusionConfig& config);

}  // namespace ilm
