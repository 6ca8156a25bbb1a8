#include "ilm/core/fused_localizer.hpp"

#include <utility>

namespace ilm {

FusedLocalizer::FusedLocalizer(const FieldMap& map, const IlmConfig& solver_config,
                               const TrackerConfig& tracker_config, FusionMode mode,
                               std::unique_ptr<PoseFusion> fusion)
    : tracker_(map, solver_config, tracker_config),
      fusion_(fusion ? std::move(fusion) : std::make_unique<InOrderEkfFusion>()),
      mode_(mode),
      fusing_(mode == FusionMode::On) {}

void FusedLocalizer::set_pose(const Pose2& pose, const Eigen::Matrix3d& covariance, double t) {
  tracker_.set_pose(pose, t);
  fusion_->reset(pose, covariance, t);
}

void FusedLocalizer::add_odometry(double t, const Odometry& odometry) {
  if (mode_ == FusionMode::Off || !odometry.is_finite()) return;
  if (mode_ == FusionMode::Auto) fusing_ = true;
  fusion_->add_odometry(t, odometry);
}

const TrackUpdate& FusedLocalizer::add_frame(double t, const std::vector<Observation>& observations) {
  // The guess is the filter's pose at the frame's stamp where the filter can predict there
  // (InOrderEkfFusion); a filter with a history gives the pose of its newest odometry, at or just
  // before the frame (a log writes the odometry of a stamp before its frame).
  const bool use_prior = fusing_ && fusion_->initialized();
  if (use_prior) fusion_->advance_to(t);
  const Pose2 prior = fusion_->pose();
  const Eigen::Matrix3d prior_covariance = fusion_->covariance();
  const TrackUpdate& u =
      tracker_.update(t, observations, use_prior ? &prior : nullptr, use_prior ? &prior_covariance : nullptr);
  if (fusing_ && u.accepted) {
    // A relocalized pose starts the filter afresh at the frame's stamp: it has nothing to do with
    // the old state, but the odometry since then still applies.
    if (u.relocalized && fusion_->initialized())
      fusion_->restore(t, u.result.pose, u.result.covariance);
    else
      fusion_->add_estimate(t, u.result.pose, u.result.covariance);
  }
  return u;
}

std::optional<Pose2> FusedLocalizer::fused_pose() const {
  if (!fusing_ || !fusion_->initialized()) return std::nullopt;
  return fusion_->pose();
}

}  // namespace ilm
