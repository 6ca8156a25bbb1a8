// ParticleFusion on FusionHistory: the particle set and the random generator's state after every
// event, one step of the filter as the history replays it, and the estimate's gate. The filter
// steps themselves are in particle_fusion_filter.cpp.
#include "ilm/core/fusion/particle_fusion.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <limits>

namespace ilm {
namespace {

constexpr double kNever = -std::numeric_limits<double>::infinity();
/// A cloud whose variance on some axis is this many times the estimate's (5 sigma) cannot be
/// weighed by it with N particles (ParticleFusion::correct).
constexpr double kWidePrior = 25.0;

const ParticleFusionConfig& validated(const ParticleFusionConfig& config) {
  config.validate();
  return config;
}

}  // namespace

ParticleFusion::ParticleFusion(const ParticleFusionConfig& config, const FusionHistoryConfig& history)
    : config_(validated(config)),
      history_config_(history),
      n_(static_cast<std::size_t>(config_.particles)),
      history_(history),
      states_(history_.slots()),
      pool_(history_.slots() * n_),
      weights_(n_),
      log_likelihoods_(n_),
      indices_(n_),
      scratch_(n_) {
  states_[history_.newest_slot()].rng = FastRng(config_.seed);
}

double ParticleFusion::effective_sample_size() const {
  double sum_sq = 0.0;
  const FusionParticle* p = particles();
  for (std::size_t i = 0; i < n_; ++i) sum_sq += p[i].weight * p[i].weight;
  return sum_sq > 0.0 ? 1.0 / sum_sq : 0.0;
}

void ParticleFusion::reset(const Pose2& pose, const Eigen::Matrix3d& covariance, double t) {
  const std::size_t kept = history_.reset(t);
  State& state = states_[kept];
  const FastRng rng = state.rng;  // the stream goes on: a reset does not repeat earlier draws
  state = State{};
  state.rng = rng;
  state.initialized = true;
  state.time = t;
  scatter(slot(kept), state.rng, pose, covariance);
  update_moments();
}

FusionOutcome ParticleFusion::add_odometry(double t, const Odometry& odometry) {
  const FusionOutcome outcome = history_.add_odometry(t, odometry, *this);
  update_moments();
  return outcome;
}

FusionOutcome ParticleFusion::add_estimate(double t, const Pose2& z, const Eigen::Matrix3d& r) {
  const FusionOutcome outcome = history_.add_estimate(t, z, r, *this);
  update_moments();
  return outcome;
}

FusionOutcome ParticleFusion::restore(double t, const Pose2& pose, const Eigen::Matrix3d& covariance) {
  const FusionOutcome outcome = history_.restore(t, pose, covariance, *this);
  update_moments();
  return outcome;
}

void ParticleFusion::copy_state(std::size_t before, std::size_t after) {
  states_[after] = states_[before];
  if (states_[before].initialized) std::copy_n(slot(before), n_, slot(after));
}

void ParticleFusion::rebased(std::size_t index, double t, double unknown_seconds) {
  State& state = states_[index];
  state.time = t;
  if (state.initialized)
    spread(slot(index), state.rng, unknown_motion_variance(history_config_, unknown_seconds));
}

FusionOutcome ParticleFusion::step(const FusionEvent& event, const Odometry* velocity, double held_until,
                                   double /*t_before: the particles keep their own time*/, std::size_t before,
                                   std::size_t after) {
  copy_state(before, after);
  State& state = states_[after];
  const FusionOutcome outcome = apply(event, velocity, held_until, state, slot(after));
  if (outcome == FusionOutcome::Gated || outcome == FusionOutcome::Invalid) {
    // The estimate leaves particles, generator and time as they were (only the rejection count
    // moves), so a filter that never saw it would be in the same state.
    const int rejections = state.consecutive_rejections;
    copy_state(before, after);
    state.consecutive_rejections = rejections;
  }
  return outcome;
}

FusionOutcome ParticleFusion::apply(const FusionEvent& event, const Odometry* velocity, double held_until,
                                    State& state, FusionParticle* p) {
  // Motion model X_{k+1} = X_k + R3(theta_k) U_k dt with the velocity that held since state.time,
  // while it held; after that, no odometry came: the motion is unknown, the cloud spreads.
  if (state.initialized && velocity && state.time != kNever && event.t > state.time) {
    const double held = std::min(event.t, held_until) - state.time;
    if (held > 0.0) predict(p, state.rng, *velocity, held);
    const double unknown = event.t - std::max(state.time, held_until);
    if (unknown > 0.0) spread(p, state.rng, unknown_motion_variance(history_config_, unknown));
  }
  state.time = std::max(state.time, event.t);
  if (!event.is_estimate()) return FusionOutcome::Predicted;
  if (event.kind == FusionEvent::Kind::Restore || !state.initialized) {
    scatter(p, state.rng, event.z, event.r);
    state.initialized = true;
    state.consecutive_rejections = 0;
    return FusionOutcome::Reset;
  }
  return correct(event, state, p);
}

FusionOutcome ParticleFusion::correct(const FusionEvent& event, State& state, FusionParticle* p) {
  Pose2 mean;
  Eigen::Matrix3d cloud;
  particle_moments(p, n_, mean, cloud);
  const Eigen::Vector3d innovation(event.z.x - mean.x, event.z.y - mean.y,
                                   wrap_angle(event.z.theta - mean.theta));
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(cloud + event.r);
  if (!lu.isInvertible()) return FusionOutcome::Invalid;
  const double mahalanobis_sq = innovation.dot(lu.solve(innovation));
  if (config_.mahalanobis_gate > 0.0 && !(mahalanobis_sq <= config_.mahalanobis_gate)) {
    // A lost pose is refused forever by the gate: after too many rejections in a row the cloud is
    // re-drawn around the estimate (the EKF fusion's rule; the counter is replayed state).
    const int limit = config_.reset_after_rejections;
    if (limit > 0 && ++state.consecutive_rejections > limit) {
      scatter(p, state.rng, event.z, event.r);
      state.consecutive_rejections = 0;
      return FusionOutcome::Reset;
    }
    return FusionOutcome::Gated;
  }
  state.consecutive_rejections = 0;
  if (((cloud.diagonal().array() > kWidePrior * event.r.diagonal().array())).any()) {
    // After a time of unknown motion (no odometry) or a relocalization the cloud is far wider than
    // the estimate: a handful of particles, or one, would land in the estimate's likelihood and
    // take all the weight, and the resampled cloud would sit on them. Its moments and the estimate
    // give the Gaussian posterior (the EKF's correction), and the cloud is redrawn from it.
    const Eigen::Matrix3d k = cloud * lu.inverse();
    const Eigen::Vector3d dx = k * innovation;
    const Pose2 posterior{mean.x + dx.x(), mean.y + dx.y(), wrap_angle(mean.theta + dx.z())};
    const Eigen::Matrix3d i_k = Eigen::Matrix3d::Identity() - k;
    scatter(p, state.rng, posterior, i_k * cloud * i_k.transpose() + k * event.r * k.transpose());
    return FusionOutcome::Applied;
  }
  weigh(p, state.rng, event.z, event.r.inverse());
  return FusionOutcome::Applied;
}

void ParticleFusion::update_moments() {
  // After every call, placed or not: an event that was not placed leaves the newest state as it
  // was, and the same moments come out.
  if (!current().initialized) return;
  particle_moments(particles(), n_, pose_, covariance_);
}

}  // namespace ilm
