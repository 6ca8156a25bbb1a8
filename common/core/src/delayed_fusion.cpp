#include "ilm/core/delayed_fusion.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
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

bool is_covariance(const Eigen::Matrix3d& r) {
  if (!r.allFinite()) return false;
  const double scale = std::max(1.0, r.cwiseAbs().maxCoeff());
  if ((r - r.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return false;
  const Eigen::LLT<Eigen::Matrix3d> llt(r);
  return llt.info() == Eigen::Success;
}

}  // namespace

DelayedFusion::DelayedFusion(const EkfConfig& ekf_config, const DelayedFusionConfig& config)
    : ekf_config_(ekf_config),
      config_(config),
      ekf_(stepping_config(ekf_config)),
      base_time_(kNever),
      last_odometry_time_(kNever) {
  config_.capacity = std::max<std::size_t>(config_.capacity, 2);
  events_.reserve(config_.capacity);
}

double DelayedFusion::time() const {
  return events_.empty() ? base_time_ : events_.back().t;
}

bool DelayedFusion::too_far_ahead(double t) const {
  const double newest = time();
  return newest != kNever && t > newest + config_.max_estimate_lead;
}

void DelayedFusion::reset(const Pose2& pose, const Eigen::Matrix3d& covariance, double t) {
  events_.clear();
  base_ = State{};
  base_.initialized = true;
  base_.pose = pose;
  base_.covariance = covariance;
  base_time_ = t;
  last_odometry_time_ = t;
  unplaceable_odometry_ = 0;
  last_replayed_ = 0;
}

FusionOutcome DelayedFusion::add_odometry(double t, const Odometry& odometry) {
  if (!std::isfinite(t) || !odometry.is_finite() || std::abs(odometry.v_forward) > config_.max_speed ||
      std::abs(odometry.v_side) > config_.max_speed || std::abs(odometry.yaw_rate) > config_.max_yaw_rate)
    return FusionOutcome::Invalid;
  if (config_.rebase_after > 0 && unplaceable_odometry_ >= config_.rebase_after) {
    const State state = current();
    events_.clear();
    base_ = state;
    base_time_ = last_odometry_time_ = t;
  }
  Event event;
  event.t = t;
  event.odometry = odometry;
  const bool jumped = last_odometry_time_ != kNever && t > last_odometry_time_ + config_.max_odometry_gap;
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

FusionOutcome DelayedFusion::add_estimate(double t, const Pose2& z, const Eigen::Matrix3d& r) {
  if (!std::isfinite(t) || !z.is_finite() || !is_covariance(r) || too_far_ahead(t))
    return FusionOutcome::Invalid;
  Event event;
  event.t = t;
  event.is_estimate = true;
  event.z = z;
  event.r = r;
  return insert(event);
}

FusionOutcome DelayedFusion::restore(double t, const Pose2& pose, const Eigen::Matrix3d& covariance) {
  if (!std::isfinite(t) || !pose.is_finite() || !is_covariance(covariance) || too_far_ahead(t))
    return FusionOutcome::Invalid;
  Event event;
  event.t = t;
  event.is_estimate = event.is_restore = true;
  event.z = pose;
  event.r = covariance;
  return insert(event);
}

void DelayedFusion::drop_oldest() {
  base_ = events_.front().after;
  base_time_ = events_.front().t;
  events_.erase(events_.begin());  // within the reserved capacity: no allocation
}

FusionOutcome DelayedFusion::insert(const Event& event) {
  const double newest = time();
  if (event.t < base_time_ || (newest != kNever && event.t < newest - config_.buffer_seconds))
    return FusionOutcome::TooOld;
  if (events_.size() == config_.capacity) {
    drop_oldest();
    if (event.t < base_time_) return FusionOutcome::TooOld;
  }
  // After every event with the same or an earlier stamp (a stamp-order filter's tie rule).
  const auto position = std::upper_bound(events_.begin(), events_.end(), event.t,
                                         [](double t, const Event& e) { return t < e.t; });
  const std::size_t index = static_cast<std::size_t>(position - events_.begin());
  events_.insert(position, event);
  replay(index);
  const FusionOutcome outcome = events_[index].outcome;
  // Keep one event at or before the window's start, so that every stamp inside it can be placed.
  const double window_start = time() - config_.buffer_seconds;
  while (events_.size() > 1 && events_[1].t <= window_start) drop_oldest();
  return outcome;
}

void DelayedFusion::replay(std::size_t from) {
  State state = from == 0 ? base_ : events_[from - 1].after;
  double t_before = from == 0 ? base_time_ : events_[from - 1].t;
  for (std::size_t k = from; k < events_.size(); ++k) {
    events_[k].outcome = apply(events_[k], state, t_before);
    events_[k].after = state;
    t_before = events_[k].t;
  }
  last_replayed_ = events_.size() - from;
}

FusionOutcome DelayedFusion::apply(Event& event, State& state, double t_before) {
  if (state.initialized)
    ekf_.reset(state.pose, state.covariance);
  else
    ekf_ = PoseEkf(stepping_config(ekf_config_));
  // Motion model X_{k+1} = X_k + R3(theta_k) U_k dt with the velocity that held since t_before.
  // Before the first odometry sample the velocity is unknown: the first sample's is the best guess
  // for the gap (a state restored from a previous instance is stamped before this one's odometry).
  const Odometry* u = state.have_odometry ? &state.odometry : event.is_estimate ? nullptr : &event.odometry;
  if (u && t_before != kNever && event.t > t_before) ekf_.predict(*u, event.t - t_before);
  FusionOutcome outcome = FusionOutcome::Predicted;
  if (!event.is_estimate) {
    state.odometry = event.odometry;
    state.have_odometry = true;
  } else if (event.is_restore) {
    ekf_.reset(event.z, event.r);
    state.consecutive_rejections = 0;
    outcome = FusionOutcome::Reset;
  } else {
    switch (ekf_.correct(event.z, event.r)) {
      case CorrectionOutcome::Applied:
        outcome = FusionOutcome::Applied;
        state.consecutive_rejections = 0;
        break;
      case CorrectionOutcome::Reset:
        outcome = FusionOutcome::Reset;
        state.consecutive_rejections = 0;
        break;
      case CorrectionOutcome::Invalid:
        outcome = FusionOutcome::Invalid;
        break;
      case CorrectionOutcome::Gated: {
        // A lost pose is refused forever by the gate: after too many rejections in a row the
        // filter takes the estimate (PoseEkf's rule, kept here so that it survives replays).
        const int limit = ekf_config_.reset_after_rejections;
        if (limit > 0 && ++state.consecutive_rejections > limit) {
          ekf_.reset(event.z, event.r);
          state.consecutive_rejections = 0;
          outcome = FusionOutcome::Reset;
        } else {
          outcome = FusionOutcome::Gated;
        }
        break;
      }
    }
  }
  state.initialized = ekf_.initialized();
  if (state.initialized) {
    state.pose = ekf_.pose();
    state.covariance = ekf_.covariance();
  }
  return outcome;
}

}  // namespace ilm
