#include "ilm/core/fusion/pose_fusion_factory.hpp"

namespace ilm {

std::string_view to_string(FusionFilter filter) {
  switch (filter) {
    case FusionFilter::Ekf:
      return "ekf";
    case FusionFilter::Particle:
      return "particle";
  }
  return "unknown";
}

std::optional<FusionFilter> fusion_filter_from_string(std::string_view name) {
  if (name == "ekf") return FusionFilter::Ekf;
  if (name == "particle") return FusionFilter::Particle;
  return std::nullopt;
}

std::unique_ptr<PoseFusion> make_pose_fusion(const PoseFusionConfig& config) {
  if (config.filter == FusionFilter::Particle)
    return std::make_unique<ParticleFusion>(config.particle, config.history);
  return std::make_unique<EkfFusion>(config.ekf, config.history);
}

}  // namespace ilm
