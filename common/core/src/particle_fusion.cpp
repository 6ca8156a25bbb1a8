// ParticleFusion's history: events in stamp order with the particle set after each, insertion of a
// late event at its stamp and replay of the later ones (the scheme of DelayedFusion, with the
// random generator's state replayed too). The filter steps are in particle_fusion_filter.cpp.
#include "ilm/core/particle_fusion.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace ilm {
namespace {

constexpr double kNever = -std::numeric_limits<double>::infinity();

bool is_covariance(const Eigen::Matrix3d& r) {
  if (!r.allFinite()) return false;
  const double scale = std::max(1.0, r.cwiseAbs().maxCoeff());
  if ((r - r.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return false;
  const Eigen::LLT<Eigen::Matrix3d> llt(r);
  return llt.info() == Eigen::Success;
}

}  // namespace

ParticleFusion::ParticleFusion(const ParticleFusionConfig& config, const DelayedFusionConfig& history)
    : config_(config), history_(history), base_time_(kNever), last_odometry_time_(kNever) {
  config_.validate();
  history_.capacity = std::max<std::size_t>(history_.capacity, 2);
  n_ = static_cast<std::size_t>(config_.particles);
  pool_.resize((history_.capacity + 1) * n_);
  free_slots_.reserve(history_.capacity + 1);
  events_.reserve(history_.capacity);
  weights_.resize(n_);
  log_likelihoods_.resize(n_);
  indices_.resize(n_);
  scratch_.resize(n_);
  base_.rng = FastRng(config_.seed);
  free_all_slots_except(0);
  base_.slot = 0;
}

double ParticleFusion::newest_stamp() const {
  return events_.empty() ? base_time_ : events_.back().t;
}

double ParticleFusion::effective_sample_size() const {
  double sum_sq = 0.0;
  const FusionParticle* p = particles();
  for (std::size_t i = 0; i < n_; ++i) sum_sq += p[i].weight * p[i].weight;
  return sum_sq > 0.0 ? 1.0 / sum_sq : 0.0;
}

bool ParticleFusion::too_far_ahead(double t) const {
  const double newest = newest_stamp();
  return newest != kNever && t > newest + history_.max_estimate_lead;
}

void ParticleFusion::free_all_slots_except(std::size_t keep) {
  free_slots_.clear();  // within the reserved capacity: no allocation
  for (std::size_t s = history_.capacity + 1; s-- > 0;)
    if (s != keep) free_slots_.push_back(s);
}

void ParticleFusion::reset(const Pose2& pose, const Eigen::Matrix3d& covariance, double t) {
  const State kept = current();
  events_.clear();
  free_all_slots_except(kept.slot);
  base_ = State{};
  base_.rng = kept.rng;  // the stream goes on: a reset does not repeat earlier draws
  base_.slot = kept.slot;
  base_.initialized = true;
  base_.time = t;
  scatter(slot(base_.slot), base_.rng, pose, covariance);
  base_time_ = t;
  last_odometry_time_ = t;
  unplaceable_odometry_ = 0;
  last_replayed_ = 0;
  update_moments();
}

FusionOutcome ParticleFusion::add_odometry(double t, const Odometry& odometry) {
  if (!std::isfinite(t) || !odometry.is_finite() || std::abs(odometry.v_forward) > history_.max_speed ||
      std::abs(odometry.v_side) > history_.max_speed || std::abs(odometry.yaw_rate) > history_.max_yaw_rate)
    return FusionOutcome::Invalid;
  if (history_.rebase_after > 0 && unplaceable_odometry_ >= history_.rebase_after) {
    // The source's clock really jumped: continue from the current state on the new timeline.
    base_ = current();
    events_.clear();
    free_all_slots_except(base_.slot);
    base_time_ = last_odometry_time_ = base_.time = t;
  }
  Event event;
  event.t = t;
  event.odometry = odometry;
  const bool jumped = last_odometry_time_ != kNever && t > last_odometry_time_ + history_.max_odometry_gap;
  const FusionOutcome outcome = t < last_odometry_time_ ? FusionOutcome::Backwards
                                : jumped                ? FusionOutcome::Jumped
                                                        : insert(event);
  if (outcome == FusionOutcome::Backwards || outcome == FusionOutcome::TooOld || jumped) {
    ++unplaceable_odometry_;
  } else {
    unplaceable_odometry_ = 0;
    last_odometry_time_ = t;
  }
  return outcome;
}

FusionOutcome ParticleFusion::add_estimate(double t, const Pose2& z, const Eigen::Matrix3d& r) {
  if (!std::isfinite(t) || !z.is_finite() || !is_covariance(r) || too_far_ahead(t))
    return FusionOutcome::Invalid;
  Event event;
  event.t = t;
  event.is_estimate = true;
  event.z = z;
  event.r = r;
  return insert(event);
}

FusionOutcome ParticleFusion::restore(double t, const Pose2& pose, const Eigen::Matrix3d& covariance) {
  if (!std::isfinite(t) || !pose.is_finite() || !is_covariance(covariance) || too_far_ahead(t))
    return FusionOutcome::Invalid;
  Event event;
  event.t = t;
  event.is_estimate = event.is_restore = true;
  event.z = pose;
  event.r = covariance;
  return insert(event);
}

void ParticleFusion::drop_oldest() {
  free_slots_.push_back(base_.slot);
  base_ = events_.front().after;
  base_time_ = events_.front().t;
  events_.erase(events_.begin());  // within the reserved capacity: no allocation
}

FusionOutcome ParticleFusion::insert(Event event) {
  const double newest = newest_stamp();
  if (event.t < base_time_ || (newest != kNever && event.t < newest - history_.buffer_seconds))
    return FusionOutcome::TooOld;
  if (events_.size() == history_.capacity) {
    drop_oldest();
    if (event.t < base_time_) return FusionOutcome::TooOld;
  }
  event.after.slot = free_slots_.back();  // the event keeps this slot for its whole life
  free_slots_.pop_back();
  // After every event with the same or an earlier stamp (a stamp-order filter's tie rule).
  const auto position = std::upper_bound(events_.begin(), events_.end(), event.t,
                                         [](double t, const Event& e) { return t < e.t; });
  const std::size_t index = static_cast<std::size_t>(position - events_.begin());
  events_.insert(position, event);
  replay(index);
  const FusionOutcome outcome = events_[index].outcome;
  // Keep one event at or before the window's start, so that every stamp inside it can be placed.
  const double window_start = newest_stamp() - history_.buffer_seconds;
  while (events_.size() > 1 && events_[1].t <= window_start) drop_oldest();
  update_moments();
  return outcome;
}

void ParticleFusion::replay(std::size_t from) {
  for (std::size_t k = from; k < events_.size(); ++k) {
    const State& before = k == 0 ? base_ : events_[k - 1].after;
    State state = before;
    state.slot = events_[k].after.slot;
    if (before.initialized) std::copy_n(slot(before.slot), n_, slot(state.slot));
    const FusionOutcome outcome = apply(events_[k], state);
    if (outcome == FusionOutcome::Gated || outcome == FusionOutcome::Invalid) {
      // The estimate leaves particles, generator and time as they were (only the rejection count
      // moves), so a filter that never saw it would be in the same state.
      const int rejections = state.consecutive_rejections;
      state = before;
      state.slot = events_[k].after.slot;
      state.consecutive_rejections = rejections;
      if (before.initialized) std::copy_n(slot(before.slot), n_, slot(state.slot));
    }
    events_[k].outcome = outcome;
    events_[k].after = state;
  }
  last_replayed_ = events_.size() - from;
}

FusionOutcome ParticleFusion::apply(const Event& event, State& state) {
  // Motion model X_{k+1} = X_k + R3(theta_k) U_k dt with the velocity that held since state.time.
  // Before the first odometry sample the velocity is unknown: the first sample's is the best guess
  // for the gap (DelayedFusion's rule).
  const Odometry* u = state.have_odometry ? &state.odometry : event.is_estimate ? nullptr : &event.odometry;
  if (state.initialized && u && state.time != kNever && event.t > state.time)
    predict(slot(state.slot), state.rng, *u, event.t - state.time);
  state.time = std::max(state.time, event.t);
  if (!event.is_estimate) {
    state.odometry = event.odometry;
    state.have_odometry = true;
    return FusionOutcome::Predicted;
  }
  if (event.is_restore || !state.initialized) {
    scatter(slot(state.slot), state.rng, event.z, event.r);
    state.initialized = true;
    state.consecutive_rejections = 0;
    return FusionOutcome::Reset;
  }
  return correct(event, state);
}

FusionOutcome ParticleFusion::correct(const Event& event, State& state) {
  FusionParticle* p = slot(state.slot);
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
  weigh(p, state.rng, event.z, event.r.inverse());
  return FusionOutcome::Applied;
}

void ParticleFusion::update_moments() {
  const State& state = current();
  if (!state.initialized) return;
  particle_moments(slot(state.slot), n_, pose_, covariance_);
}

}  // namespace ilm
