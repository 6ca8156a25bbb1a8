#include "ilm/core/fusion/fusion_history.hpp"

#include <Eigen/Cholesky>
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

Eigen::Vector3d unknown_motion_variance(const FusionHistoryConfig& config, double seconds) {
  const double t = std::max(seconds, 0.0);
  const double position = config.gap_max_speed * t;
  const double heading = std::min(config.gap_max_turn_rate * t, M_PI);
  return {position * position, position * position, heading * heading};
}

FusionHistory::FusionHistory(const FusionHistoryConfig& config)
    : config_(config), base_time_(kNever), last_odometry_time_(kNever) {
  config_.capacity = std::max<std::size_t>(config_.capacity, 2);
  entries_.reserve(config_.capacity);
  free_slots_.reserve(slots());
  free_all_slots_except(base_.slot);
}

bool FusionHistory::too_far_ahead(double t) const {
  const double newest = newest_stamp();
  return newest != kNever && t > newest + config_.max_estimate_lead;
}

void FusionHistory::free_all_slots_except(std::size_t keep) {
  free_slots_.clear();  // within the reserved capacity: no allocation
  for (std::size_t s = slots(); s-- > 0;)
    if (s != keep) free_slots_.push_back(s);
}

std::size_t FusionHistory::reset(double t) {
  base_ = StateRef{newest_slot(), Hold{}};
  entries_.clear();
  free_all_slots_except(base_.slot);
  base_time_ = t;
  last_odometry_time_ = t;
  unplaceable_odometry_ = 0;
  last_replayed_ = 0;
  return base_.slot;
}

FusionOutcome FusionHistory::add_odometry(double t, const Odometry& odometry, Filter& filter) {
  if (!std::isfinite(t) || !odometry.is_finite() || std::abs(odometry.v_forward) > config_.max_speed ||
      std::abs(odometry.v_side) > config_.max_speed || std::abs(odometry.yaw_rate) > config_.max_yaw_rate)
    return FusionOutcome::Invalid;
  if (config_.rebase_after > 0 && unplaceable_odometry_ >= config_.rebase_after) {
    // The source's clock really jumped: continue from the newest state on the new timeline.
    base_ = newest();
    entries_.clear();
    free_all_slots_except(base_.slot);
    base_time_ = last_odometry_time_ = t;
    // The robot walked on while its samples were dropped: as long as they span, and one sample
    // period before the first (taken as the timeout: unknown either way).
    filter.rebased(base_.slot, t, std::max(t - first_unplaceable_, 0.0) + config_.odometry_timeout);
  }
  FusionEvent event;
  event.t = t;
  event.odometry = odometry;
  const bool jumped = last_odometry_time_ != kNever && t > last_odometry_time_ + config_.max_odometry_gap;
  const FusionOutcome outcome = t < last_odometry_time_ ? FusionOutcome::Backwards
                                : jumped                ? FusionOutcome::Jumped
                                                        : insert(event, filter);
  if (outcome == FusionOutcome::Backwards || outcome == FusionOutcome::TooOld || jumped) {
    if (unplaceable_odometry_++ == 0) first_unplaceable_ = t;
  } else {
    unplaceable_odometry_ = 0;
    last_odometry_time_ = t;
  }
  return outcome;
}

FusionOutcome FusionHistory::add_estimate(double t, const Pose2& z, const Eigen::Matrix3d& r,
                                          Filter& filter) {
  return add_pose(FusionEvent::Kind::Estimate, t, z, r, filter);
}

FusionOutcome FusionHistory::restore(double t, const Pose2& pose, const Eigen::Matrix3d& covariance,
                                     Filter& filter) {
  return add_pose(FusionEvent::Kind::Restore, t, pose, covariance, filter);
}

FusionOutcome FusionHistory::add_pose(FusionEvent::Kind kind, double t, const Pose2& z,
                                      const Eigen::Matrix3d& r, Filter& filter) {
  if (!std::isfinite(t) || !z.is_finite() || !is_covariance(r) || too_far_ahead(t))
    return FusionOutcome::Invalid;
  FusionEvent event;
  event.t = t;
  event.kind = kind;
  event.z = z;
  event.r = r;
  return insert(event, filter);
}

void FusionHistory::drop_oldest() {
  free_slots_.push_back(base_.slot);
  base_ = entries_.front().after;
  base_time_ = entries_.front().event.t;
  entries_.erase(entries_.begin());  // within the reserved capacity: no allocation
}

FusionOutcome FusionHistory::insert(const FusionEvent& event, Filter& filter) {
  const double newest = newest_stamp();
  if (event.t < base_time_ || (newest != kNever && event.t < newest - config_.buffer_seconds))
    return FusionOutcome::TooOld;
  if (entries_.size() == config_.capacity) {
    drop_oldest();
    if (event.t < base_time_) return FusionOutcome::TooOld;
  }
  Entry entry;
  entry.event = event;
  entry.after.slot = free_slots_.back();
  free_slots_.pop_back();
  // After every event with the same or an earlier stamp (a stamp-order filter's tie rule).
  const auto position = std::upper_bound(entries_.begin(), entries_.end(), event.t,
                                         [](double t, const Entry& e) { return t < e.event.t; });
  const std::size_t index = static_cast<std::size_t>(position - entries_.begin());
  entries_.insert(position, entry);
  replay(index, filter);
  const FusionOutcome outcome = entries_[index].outcome;
  // Keep one event at or before the window's start, so that every stamp inside it can be placed.
  const double window_start = newest_stamp() - config_.buffer_seconds;
  while (entries_.size() > 1 && entries_[1].event.t <= window_start) drop_oldest();
  return outcome;
}

void FusionHistory::replay(std::size_t from, Filter& filter) {
  for (std::size_t k = from; k < entries_.size(); ++k) {
    const StateRef& before = k == 0 ? base_ : entries_[k - 1].after;
    const double t_before = k == 0 ? base_time_ : entries_[k - 1].event.t;
    Entry& entry = entries_[k];
    const bool is_odometry = !entry.event.is_estimate();
    // U_k of the motion model X_{k+1} = X_k + R3(theta_k) U_k dt: the velocity held since t_before.
    const Odometry* velocity = before.hold.known ? &before.hold.velocity
                               : is_odometry     ? &entry.event.odometry
                                                 : nullptr;
    // A sample's velocity holds for odometry_timeout; the first sample's own (guessed backwards
    // over the time before it) has no end.
    const double held_until = before.hold.known ? before.hold.since + config_.odometry_timeout
                                                : std::numeric_limits<double>::infinity();
    entry.outcome = filter.step(entry.event, velocity, held_until, t_before, before.slot, entry.after.slot);
    entry.after.hold = is_odometry ? Hold{true, entry.event.odometry, entry.event.t} : before.hold;
  }
  last_replayed_ = entries_.size() - from;
}

}  // namespace ilm
