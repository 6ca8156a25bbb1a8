#include "ilm/core/tracker.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace ilm {

std::string_view to_string(TrackState state) {
  switch (state) {
    case TrackState::Initializing:
      return "initializing";
    case TrackState::Tracking:
      return "tracking";
    case TrackState::Lost:
      return "lost";
  }
  return "unknown";
}

Tracker::Tracker(const FieldMap& map, const IlmConfig& solver_config, const TrackerConfig& config)
    : solver_(map, solver_config), global_(map, solver_config, config.global), config_(config) {
  update_.result.matches.reserve(static_cast<std::size_t>(solver_config.max_observations));
  retry_scratch_.matches.reserve(static_cast<std::size_t>(solver_config.max_observations));
}

void Tracker::set_pose(const Pose2& pose, double t) {
  pose_ = pose;
  pose_time_ = t;
  has_pose_ = true;
  rejections_ = 0;
  state_ = TrackState::Tracking;
}

const TrackUpdate& Tracker::update(double t, const std::vector<Observation>& observations,
                                   const Pose2* prior) {
  update_.accepted = update_.relocalized = update_.implausible_jump = false;
  update_.candidates.clear();
  switch (state_) {
    case TrackState::Initializing:
      relocalize(t, observations, false);
      break;
    case TrackState::Tracking:
      track(t, observations, prior);
      break;
    case TrackState::Lost:
      // Lost is not blind: the frame may still fit near the last pose (or the fused prior), which
      // is cheaper and safer than the symmetric whole-field search.
      track(t, observations, prior);
      if (update_.accepted) break;
      if (pending_)
        confirm_pending(t, observations);
      else
        relocalize(t, observations, config_.relocalize_anywhere);
      break;
  }
  update_.state = state_;
  return update_;
}

bool Tracker::confident(const SolveResult& r) const {
  return r.ok() && r.inliers >= config_.confident_min_inliers &&
         r.mean_error < config_.confident_max_mean_error;
}

// The mirror image explains the frame equally well (the field is point-symmetric): a fix whose
// mirror is nearer the reference is more likely the mirror's. Against a fused prior, which is
// current, heading counts too (1 m per radian, as in relocalize()): near the centre spot a pose and
// its mirror are close in position but half a turn apart, and position alone rejected correct
// fixes there (21 of the 91 frames rejected on the X shape, seed 3, which crosses the centre twice).
// The last accepted pose's heading is as old as that fix (the robot may have turned since), so
// without a prior position alone decides, as before (with heading, ILM alone took a wrong
// three-landmark fix while lost on a hard zigzag and stayed in the wrong half: 5.0 m RMSE).
bool Tracker::mirror_is_nearer(const Pose2& pose, const Pose2& reference, bool reference_is_prior) const {
  const auto distance = [&](const Pose2& p) {
    return position_distance(p, reference) + (reference_is_prior ? heading_distance(p, reference) : 0.0);
  };
  return distance(mirrored_through_centre(pose)) < distance(pose);
}

bool Tracker::acceptable(const SolveResult& r, const Pose2& reference, double dt,
                         bool reference_is_prior) const {
  if (!r.ok()) return false;
  const double distance = position_distance(r.pose, reference);
  if (mirror_is_nearer(r.pose, reference, reference_is_prior)) return false;
  dt = std::max(0.0, dt);
  return distance <= std::min(config_.max_speed * dt + config_.jump_margin, config_.max_jump) &&
         heading_distance(r.pose, reference) <= config_.max_turn_rate * dt + config_.heading_margin;
}

void Tracker::accept(double t, bool clears_rejections) {
  pose_ = update_.result.pose;
  pose_time_ = t;
  has_pose_ = true;
  if (clears_rejections) rejections_ = 0;
  pending_ = false;
  state_ = TrackState::Tracking;
  update_.accepted = true;
}

void Tracker::track(double t, const std::vector<Observation>& observations, const Pose2* prior) {
  const bool has_prior = prior && prior->is_finite();
  const Pose2& guess = has_prior ? *prior : pose_;
  // A prior is current; the last accepted pose is as old as the last accepted frame.
  // Never negative: the caller may have moved to a new timeline (a restarted replay).
  const double dt = has_prior ? 0.0 : std::max(0.0, t - pose_time_);
  solver_.solve(observations.data(), static_cast<int>(observations.size()), guess, update_.result);
  // One landmark (single_landmark_fix.hpp), only while tracking: when lost, the prior is what the
  // frames contradicted, and one landmark matched near it would only confirm it.
  if (has_prior && state_ == TrackState::Tracking && observations.size() == 1 &&
      update_.result.status == SolveStatus::TooFewLandmarks) {
    // One landmark near the prior is weak evidence that the prior is right (after a kidnapping one
    // often lies within the gate by chance), so it does not clear the count of contradicting frames.
    if (single_landmark_fix(solver_.map(), observations.front(), *prior, solver_.config().min_sigma,
                            config_.single_landmark, update_.result))
      accept(t, false);
    return;  // a frame with too few landmarks says nothing about being lost
  }
  // Two landmarks fix a pose with no redundancy (heading off by ~0.2 rad with the paper's noise):
  // worth fusing with odometry, which bounds how wrong it can be, but no pose to follow frame by
  // frame. Without a fused prior such a frame counts as too few landmarks (measured: with them, ILM
  // alone lost a hard zigzag for good, 2.1 m RMSE against 0.32 m; tools/evaluate_trajectories.sh).
  if (!has_prior && update_.result.ok() && update_.result.inliers < kMinInliersWithoutPrior) {
    update_.result.status = SolveStatus::TooFewLandmarks;
    return;
  }
  if (acceptable(update_.result, guess, dt, has_prior) ||
      (has_prior && consistent_with_prior(update_.result, *prior))) {
    accept(t);
    return;
  }
  if (retry_headings(observations, guess, dt)) {
    accept(t);
    return;
  }
  if (update_.result.ok()) {
    update_.implausible_jump = true;
    update_.result.status = SolveStatus::HighError;
  }
  // A frame with too few landmarks says nothing about being lost; only contradicting frames count.
  if (update_.result.status != SolveStatus::TooFewLandmarks && ++rejections_ >= config_.lost_after_rejections)
    state_ = TrackState::Lost;
}

// TrackerConfig::prior_gate: the fused prior is current (the motion since the last fix is in it),
// so only the fix's own uncertainty separates it from the prior; the filter then gates it again
// against both covariances.
bool Tracker::consistent_with_prior(const SolveResult& r, const Pose2& prior) const {
  if (!r.ok() || !(config_.prior_gate > 0.0) || mirror_is_nearer(r.pose, prior, true) ||
      position_distance(r.pose, prior) > config_.max_jump)
    return false;
  const Eigen::Vector3d d(r.pose.x - prior.x, r.pose.y - prior.y, wrap_angle(r.pose.theta - prior.theta));
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(r.covariance);
  if (ldlt.info() != Eigen::Success || !r.covariance.allFinite()) return false;
  const double d_sq = d.dot(ldlt.solve(d));
  return std::isfinite(d_sq) && d_sq >= 0.0 && d_sq <= config_.prior_gate;
}

bool Tracker::retry_headings(const std::vector<Observation>& observations, const Pose2& guess, double dt) {
  const int n = config_.heading_hypotheses;
  if (n <= 1 || static_cast<int>(observations.size()) < config_.confident_min_inliers) return false;
  bool found = false;
  double best_error = config_.confident_max_mean_error;
  for (int h = 1; h < n; ++h) {
    const Pose2 hypothesis{guess.x, guess.y, wrap_angle(guess.theta + 2.0 * M_PI * h / n)};
    solver_.solve(observations.data(), static_cast<int>(observations.size()), hypothesis, retry_scratch_);
    if (!confident(retry_scratch_) || retry_scratch_.mean_error >= best_error ||
        !acceptable(retry_scratch_, guess, dt, false))  // the heading is what is in doubt
      continue;
    best_error = retry_scratch_.mean_error;
    std::swap(retry_scratch_, update_.result);  // keeps both buffers: no allocation
    found = true;
  }
  return found;
}

void Tracker::relocalize(double t, const std::vector<Observation>& observations, bool anywhere) {
  GlobalResult g =
      anywhere ? global_.localize_anywhere(observations) : global_.localize_at_start(observations);
  update_.candidates = g.candidates;
  update_.result = std::move(g.best);
  if (g.status != SolveStatus::Ok && g.status != SolveStatus::Ambiguous) {
    update_.result.status = g.status;
    return;
  }
  // Mirrored candidates cannot be told apart from this frame; the one nearer the last known pose
  // is the better bet (a carried robot rarely lands in the opposite half, turned around).
  // Position and heading both count (1 m per radian): mirrored candidates differ by pi in heading.
  const auto distance_to_last = [&](const Candidate& c) {
    return position_distance(c.pose, pose_) + heading_distance(c.pose, pose_);
  };
  const Candidate* chosen = &g.candidates.front();
  if (has_pose_)
    for (const Candidate& c : g.candidates)
      if (distance_to_last(c) < distance_to_last(*chosen)) chosen = &c;
  if (chosen != &g.candidates.front()) {
    // Re-solve from the chosen candidate so the result's matches and covariance belong to it.
    solver_.solve(observations.data(), static_cast<int>(observations.size()), chosen->pose, update_.result);
    if (!update_.result.ok()) return;
  }
  if (anywhere && config_.relocalization_confirmations > 1) {
    pending_ = true;
    pending_pose_ = update_.result.pose;
    pending_time_ = t;
    pending_count_ = 1;
    update_.result.status = SolveStatus::NotLocalized;  // not yet: see confirm_pending()
    return;
  }
  update_.result.status = SolveStatus::Ok;
  update_.relocalized = true;
  accept(t);
}

void Tracker::confirm_pending(double t, const std::vector<Observation>& observations) {
  solver_.solve(observations.data(), static_cast<int>(observations.size()), pending_pose_, update_.result);
  if (update_.result.status == SolveStatus::TooFewLandmarks) return;  // no evidence either way
  if (!acceptable(update_.result, pending_pose_, t - pending_time_, false)) {
    pending_ = false;  // the frame contradicts the candidate: search again next frame
    if (update_.result.ok()) update_.result.status = SolveStatus::NotLocalized;
    return;
  }
  pending_pose_ = update_.result.pose;
  pending_time_ = t;
  if (++pending_count_ < config_.relocalization_confirmations) {
    update_.result.status = SolveStatus::NotLocalized;
    return;
  }
  update_.relocalized = true;
  accept(t);
}

}  // namespace ilm
