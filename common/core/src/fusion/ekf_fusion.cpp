#include "ilm/core/fusion/ekf_fusion.hpp"

#include <algorithm>
#include <limits>

namespace ilm {
namespace {

constexpr double kNever = -std::numeric_limits<double>::infinity();

/// The filter that does the steps: its own reset-after-rejections is off, because the counter has
/// to be part of the replayed state (a rollback would otherwise clear it on every late estimate).
EkfConfig stepping_config(EkfConfig config) {
  config.reset_after_rejections = 0;
  return config;
}

}  // namespace

EkfFusion::EkfFusion(const EkfConfig& ekf_config, const FusionHistoryConfig& config)
    : ekf_config_(ekf_config),
      config_(config),
      ekf_(stepping_config(ekf_config)),
      history_(config),
      states_(history_.slots()) {}

void EkfFusion::reset(const Pose2& pose, const Eigen::Matrix3d& covariance, double t) {
  State& state = states_[history_.reset(t)];
  state = State{};
  state.initialized = true;
  state.pose = pose;
  state.covariance = covariance;
}

FusionOutcome EkfFusion::add_odometry(double t, const Odometry& odometry) {
  return history_.add_odometry(t, odometry, *this);
}

FusionOutcome EkfFusion::add_estimate(double t, const Pose2& z, const Eigen::Matrix3d& r) {
  return history_.add_estimate(t, z, r, *this);
}

FusionOutcome EkfFusion::restore(double t, const Pose2& pose, const Eigen::Matrix3d& covariance) {
  return history_.restore(t, pose, covariance, *this);
}

void EkfFusion::rebased(std::size_t slot, double /*t*/, double unknown_seconds) {
  State& state = states_[slot];
  if (!state.initialized) return;
  ekf_.reset(state.pose, state.covariance);
  ekf_.inflate(unknown_motion_variance(config_, unknown_seconds));
  state.covariance = ekf_.covariance();
}

FusionOutcome EkfFusion::step(const FusionEvent& event, const Odometry* velocity, double held_until,
                              double t_before, std::size_t before, std::size_t after) {
  State& state = states_[after];
  state = states_[before];
  if (state.initialized)
    ekf_.reset(state.pose, state.covariance);
  else
    ekf_ = PoseEkf(stepping_config(ekf_config_));
  // Motion model X_{k+1} = X_k + R3(theta_k) U_k dt with the velocity that held since t_before,
  // while it held; after that, no odometry came: the motion is unknown, the covariance grows.
  if (velocity && t_before != kNever && event.t > t_before) {
    const double held = std::min(event.t, held_until) - t_before;
    if (held > 0.0) ekf_.predict(*velocity, held);
    const double unknown = event.t - std::max(t_before, held_until);
    if (unknown > 0.0) ekf_.inflate(unknown_motion_variance(config_, unknown));
  }
  const FusionOutcome outcome = event.is_estimate() ? correct(event, state) : FusionOutcome::Predicted;
  state.initialized = ekf_.initialized();
  if (state.initialized) {
    state.pose = ekf_.pose();
    state.covariance = ekf_.covariance();
  }
  return outcome;
}

FusionOutcome EkfFusion::correct(const FusionEvent& event, State& state) {
  if (event.kind == FusionEvent::Kind::Restore) {
    ekf_.reset(event.z, event.r);
    state.consecutive_rejections = 0;
    return FusionOutcome::Reset;
  }
  switch (ekf_.correct(event.z, event.r)) {
    case CorrectionOutcome::Applied:
      state.consecutive_rejections = 0;
      return FusionOutcome::Applied;
    case CorrectionOutcome::Reset:
      state.consecutive_rejections = 0;
      return FusionOutcome::Reset;
    case CorrectionOutcome::Invalid:
      return FusionOutcome::Invalid;
    case CorrectionOutcome::Gated:
      break;
  }
  // A lost pose is refused forever by the gate: after too many rejections in a row the filter
  // takes the estimate (PoseEkf's rule, kept here so that it survives replays).
  const int limit = ekf_config_.reset_after_rejections;
  if (limit > 0 && ++state.consecutive_rejections > limit) {
    ekf_.reset(event.z, event.r);
    state.consecutive_rejections = 0;
    return FusionOutcome::Reset;
  }
  return FusionOutcome::Gated;
}

}  // namespace ilm
