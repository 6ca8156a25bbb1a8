#include "ilm/core/fused_localizer.hpp"

namespace ilm {

FusedLocalizer::FusedLocalizer(const FieldMap& map, const IlmConfig& solver_config,
                               const TrackerConfig& tracker_config, FusionMode mode,
                               const EkfConfig& ekf_config)
    : tracker_(map, solver_config, tracker_config),
      ekf_(ekf_config),
      mode_(mode),
      fusing_(mode == FusionMode::On) {}

void FusedLocalizer::set_pose(const Pose2& pose, const Eigen::Matrix3d& covariance, double t) {
  tracker_.set_pose(pose, t);
  ekf_.reset(pose, covariance);
  time_ = t;
}

void FusedLocalizer::predict_to(double t) {
  if (have_odometry_ && t > time_) ekf_.predict(odometry_, t - time_);
  if (t > time_) time_ = t;
}

void FusedLocalizer::add_odometry(double t, const Odometry& odometry) {
  if (mode_ == FusionMode::Off || !odometry.is_finite()) return;
  if (mode_ == FusionMode::Auto) fusing_ = true;
  predict_to(t);
  odometry_ = odometry;
  have_odometry_ = true;
}

const TrackUpdate& FusedLocalizer::add_frame(double t, const std::vector<Observation>& observations) {
  const bool use_prior = fusing_ && ekf_.initialized();
  if (use_prior) predict_to(t);
  const Pose2 prior = ekf_.pose();
  const Eigen::Matrix3d prior_covariance = ekf_.covariance();
  const TrackUpdate& u =
      tracker_.update(t, observations, use_prior ? &prior : nullptr, use_prior ? &prior_covariance : nullptr);
  if (fusing_ && u.accepted) {
    // A relocalized pose starts the filter afresh; it has nothing to do with the old state.
    if (u.relocalized || !ekf_.initialized())
      ekf_.reset(u.result.pose, u.result.covariance);
    else
      ekf_.correct(u.result.pose, u.result.covariance);
    if (t > time_) time_ = t;
  }
  return u;
}

std::optional<Pose2> FusedLocalizer::fused_pose() const {
  if (!fusing_ || !ekf_.initialized()) return std::nullopt;
  return ekf_.pose();
}

}  // namespace ilm
