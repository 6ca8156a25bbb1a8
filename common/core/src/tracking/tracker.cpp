#include "ilm/core/tracking/tracker.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "ilm/core/estimation/pose_estimation.hpp"

namespace ilm {
namespace {

/// [m per rad] the heading's weight against the position when a relocalization chooses between a
/// pose and its mirror by the last pose (relocalize()).
constexpr double kMirrorChoiceHeadingWeight = 0.3;

}  // namespace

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
  has_previous_pose_ = false;
  rejections_ = 0;
  state_ = TrackState::Tracking;
}

void Tracker::place(std::vector<Pose2> hypotheses, bool own_half_only) {
  placement_ = std::move(hypotheses);
  placement_own_half_ = own_half_only;
  held_ = false;
  has_pose_ = has_previous_pose_ = false;  // the last pose says nothing of where it was put
  pending_ = false;
  rejections_ = 0;
  state_ = TrackState::Initializing;
}

void Tracker::hold() {
  held_ = true;
  pending_ = false;
}

const TrackUpdate& Tracker::update(double t, const std::vector<Observation>& observations, const Pose2* prior,
                                   const Eigen::Matrix3d* prior_covariance) {
  if (prior_covariance && !prior_covariance->allFinite()) prior_covariance = nullptr;
  fused_ = fused_ || prior != nullptr;
  update_.accepted = update_.relocalized = update_.implausible_jump = false;
  update_.candidates.clear();
  if (held_) {
    update_.result.status = SolveStatus::NotLocalized;
    update_.state = state_;
    return update_;
  }
  if (!config_.enabled && state_ != TrackState::Initializing) {
    track_plain(observations, prior, t);
    update_.state = state_;
    return update_;
  }
  switch (state_) {
    case TrackState::Initializing:
      relocalize(t, observations, false);
      break;
    case TrackState::Tracking:
      track(t, observations, prior, prior_covariance);
      break;
    case TrackState::Lost:
      // Lost is not blind: the frame may still fit near the last pose (or the fused prior), which
      // is cheaper and safer than the symmetric whole-field search.
      track(t, observations, prior, prior_covariance);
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

// Plain mode (TrackerConfig::enabled false): every fix is taken and is the next guess.
void Tracker::track_plain(const std::vector<Observation>& observations, const Pose2* prior, double t) {
  const Pose2& guess = prior && prior->is_finite() ? *prior : pose_;
  solver_.solve(observations.data(), static_cast<int>(observations.size()), guess, update_.result);
  if (update_.result.ok()) accept(t);
}

// The mirror image explains the frame equally well (the field is point-symmetric): a fix whose
// mirror is nearer the reference is more likely the mirror's. Heading counts too (1 m per radian,
// as in relocalize()) whenever the reference's heading is known well enough to tell the two apart:
// near the centre spot a pose and its mirror are close in position but half a turn apart, and
// position alone rejects correct fixes there (noiseless frames through the centre spot without
// odometry: 7 exact fixes in a row rejected, then a wrong one taken and followed).
bool Tracker::mirror_is_nearer(const Pose2& pose, const Pose2& reference, bool use_heading) const {
  const auto distance = [&](const Pose2& p) {
    return position_distance(p, reference) + (use_heading ? heading_distance(p, reference) : 0.0);
  };
  return distance(mirrored_through_centre(pose)) < distance(pose);
}

// A fused prior's heading is current. The last accepted pose's heading is as old as that fix: it
// still separates a pose from its mirror (half a turn away) while the robot cannot have turned a
// quarter turn since, max_turn_rate * dt + heading_margin < pi / 2; after that the robot may face
// anywhere and position alone decides (a lost robot taking a wrong fix by a stale heading stayed in
// the wrong half).
bool Tracker::held_heading_is_valid(double dt) const {
  return config_.max_turn_rate * std::max(0.0, dt) + config_.heading_margin < M_PI / 2.0;
}

// TrackerConfig::residual_noise_factor.
bool Tracker::explained_by_noise(const SolveResult& r) const {
  const double rms_noise = config_.detection_noise * std::sqrt(2.0 / 3.0);
  return r.mean_error <= config_.residual_noise_factor * rms_noise + config_.residual_floor;
}

bool Tracker::acceptable(const SolveResult& r, const Pose2& reference, double dt,
                         bool reference_is_prior) const {
  // A fix on a teammate's spot (its mirror free) contradicts the team whatever the motion says: a
  // robot carried across the field to where its mirror is near its last pose fits the frames from
  // its mirror, as if it had only turned.
  return r.ok() && explained_by_noise(r) && plausible_motion(r.pose, reference, dt, reference_is_prior) &&
         !contradicts_team(r.pose);
}

bool Tracker::plausible_motion(const Pose2& pose, const Pose2& reference, double dt,
                               bool reference_is_prior) const {
  const double distance = position_distance(pose, reference);
  if (mirror_is_nearer(pose, reference, reference_is_prior || held_heading_is_valid(dt))) return false;
  dt = std::max(0.0, dt);
  // Both the fix and the reference carry the detector's noise: two correct fixes of a robot that
  // stood still lie up to about twice the noise apart (a jump margin of exact detections alone
  // rejected 1 in 20 correct frames with the paper's noise).
  const double margin = config_.jump_margin + 2.0 * config_.detection_noise;
  return distance <= std::min(config_.max_speed * dt + margin, config_.max_jump) &&
         heading_distance(pose, reference) <= config_.max_turn_rate * dt + config_.heading_margin;
}

void Tracker::accept(double t, bool clears_rejections) {
  previous_pose_ = pose_;
  previous_pose_time_ = pose_time_;
  has_previous_pose_ = has_pose_;
  pose_ = update_.result.pose;
  pose_time_ = t;
  has_pose_ = true;
  if (clears_rejections) rejections_ = 0;
  pending_ = false;
  state_ = TrackState::Tracking;
  update_.accepted = true;
}

void Tracker::track(double t, const std::vector<Observation>& observations, const Pose2* prior,
                    const Eigen::Matrix3d* prior_covariance) {
  const bool has_prior = prior && prior->is_finite();
  const Pose2& guess = has_prior ? *prior : pose_;
  // A prior is current; the last accepted pose is as old as the last accepted frame.
  // Never negative: the caller may have moved to a new timeline (a restarted replay).
  const double dt = has_prior ? 0.0 : std::max(0.0, t - pose_time_);
  solver_.solve(observations.data(), static_cast<int>(observations.size()), guess, update_.result);
  // TrackerConfig::search_headings_after_gap.
  if (!has_prior && config_.search_headings_after_gap > 0.0 && dt > config_.search_headings_after_gap)
    best_of_headings(observations, guess, dt);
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
  // Two landmarks fix a pose with no redundancy (heading off by ~0.2 rad with the paper's noise),
  // but they fix it: the paper's ILM takes such frames, and refusing them left the tracker judging
  // later frames against a stale pose (a 58 degree camera seeing 3 landmarks a frame lost the
  // robot for good). Two of one type can be matched either way round, half a turn apart; the
  // frame gives a fix only when the reference rules the other order out.
  if (update_.result.ok() && update_.result.inliers == 2 &&
      !pair_order_is_decided(observations, update_.result, guess, dt, has_prior)) {
    update_.result.status = SolveStatus::TooFewLandmarks;
    return;
  }
  if (acceptable(update_.result, guess, dt, has_prior) ||
      (has_prior && consistent_with_prior(update_.result, *prior, prior_covariance)) ||
      (!has_prior && plausible_after_outlier(update_.result, t))) {
    accept(t);
    return;
  }
  if (retry_headings(observations, guess, dt) ||
      retry_nearby(observations, guess, dt, has_prior ? prior : nullptr, prior_covariance)) {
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

bool Tracker::pair_order_is_decided(const std::vector<Observation>& observations, const SolveResult& r,
                                    const Pose2& reference, double dt, bool reference_is_prior) const {
  const Match& a = r.matches[0];
  const Match& b = r.matches[1];
  // Distinct types fix the order; a fix the noise does not explain is rejected whatever its order.
  if (observations[a.observation].type != observations[b.observation].type || !explained_by_noise(r))
    return true;
  const Eigen::Vector2d body[2] = {observations[a.observation].p_body, observations[b.observation].p_body};
  const Eigen::Vector2d world[2] = {solver_.map().landmarks()[b.landmark].p_world,
                                    solver_.map().landmarks()[a.landmark].p_world};
  const PoseFit swapped = estimate_pose(solver_.config().estimator, body, world, nullptr, 2);
  // The swapped fit has the same residuals (two points fit exactly either way up to their
  // separation's noise), so only its motion can rule it out.
  return swapped.status != PoseFitStatus::Ok ||
         !plausible_motion(swapped.pose, reference, dt, reference_is_prior);
}

// TrackerConfig::prior_gate: the fused prior is current (the motion since the last fix is in it),
// so the fix's uncertainty and the prior's separate them, as in the filter's own gate. A prior
// that drifted while the robot saw little is uncertain, and its covariance says so: without it an
// exact two-landmark fix 0.6 m from such a prior was rejected for as long as the drift lasted.
bool Tracker::consistent_with_prior(const SolveResult& r, const Pose2& prior,
                                    const Eigen::Matrix3d* prior_covariance) const {
  if (!r.ok() || !(config_.prior_gate > 0.0) || !explained_by_noise(r) ||
      mirror_is_nearer(r.pose, prior, true) || position_distance(r.pose, prior) > config_.max_jump ||
      contradicts_team(r.pose))
    return false;
  const Eigen::Vector3d d(r.pose.x - prior.x, r.pose.y - prior.y, wrap_angle(r.pose.theta - prior.theta));
  if (!r.covariance.allFinite()) return false;
  const Eigen::Matrix3d s =
      prior_covariance ? Eigen::Matrix3d(r.covariance + *prior_covariance) : r.covariance;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(s);
  if (ldlt.info() != Eigen::Success) return false;
  const double d_sq = d.dot(ldlt.solve(d));
  return std::isfinite(d_sq) && d_sq >= 0.0 && d_sq <= config_.prior_gate;
}

// The reference of the motion tests is one noisy fix. With the paper's noise a fix of two or three
// far landmarks lands 1-1.5 m off now and then; the next correct fix is then beyond the margins
// from it (or its heading beyond heading_margin) and was rejected, where plain ILM takes it: in the
// sweep (docs/tracker-sweep.md) this was most of the scenarios with the paper's noise in which the
// tracker had fewer correct frames. Two of the last three fixes agreeing outvote the odd one: a
// fix the last accepted pose rejects is taken when the accepted pose before it explains it, under
// three conditions that keep a wrong track from walking away through the wider allowance: that
// pose is recent enough for its heading to tell a fix from its mirror (held_heading_is_valid), the
// fix's mean residual is within the RMS of the detection noise (a typical fix, not merely one the
// noise can explain), and the fix is within kOutlierAllowance times the motion allowance of the
// last pose.
bool Tracker::plausible_after_outlier(const SolveResult& r, double t) const {
  constexpr double kOutlierAllowance = 1.5;
  if (!has_previous_pose_ || state_ != TrackState::Tracking || !r.ok()) return false;
  const double previous_dt = std::max(0.0, t - previous_pose_time_);
  const double dt = std::max(0.0, t - pose_time_);
  const double rms_noise = config_.detection_noise * std::sqrt(2.0 / 3.0);
  const double jump_allowance = config_.max_speed * dt + config_.jump_margin + 2.0 * config_.detection_noise;
  const double turn_allowance = config_.max_turn_rate * dt + config_.heading_margin;
  return held_heading_is_valid(previous_dt) && r.mean_error <= rms_noise + config_.residual_floor &&
         position_distance(r.pose, pose_) <= kOutlierAllowance * jump_allowance &&
         heading_distance(r.pose, pose_) <= kOutlierAllowance * turn_allowance &&
         acceptable(r, previous_pose_, previous_dt, false);
}

// Of the fix from the held heading and those from the other heading_hypotheses, the one with the
// lowest mean error that passes the tests of a first fix (three matches at least: two fit any
// heading). A lower error alone does not overrule an acceptable fix from the held heading: with the
// paper's noise three landmarks often fit a turned heading a little better by chance (an 80 degree
// camera on a panning head, 1.5 s without a fix: a fix facing backwards with a 0.16 m mean error
// against the right one's 0.28 m, after which every correct fix was rejected for seconds). A turned
// heading wins then only with more matches or a confident fix.
void Tracker::best_of_headings(const std::vector<Observation>& observations, const Pose2& guess, double dt) {
  const int n = config_.heading_hypotheses;
  const double first_error =
      update_.result.ok() ? update_.result.mean_error : std::numeric_limits<double>::infinity();
  const bool held_is_acceptable = acceptable(update_.result, guess, dt, false);
  const int held_inliers = update_.result.inliers;
  keep_best_fix(
      observations, n - 1, [&](int i) { return other_heading(guess, i + 1, n); }, first_error,
      [&](const SolveResult& r) {
        return r.inliers >= 3 && explained_by_noise(r) && acceptable(r, guess, dt, false) &&
               (!held_is_acceptable || r.inliers > held_inliers || confident(r));
      });
}

bool Tracker::retry_headings(const std::vector<Observation>& observations, const Pose2& guess, double dt) {
  const int n = config_.heading_hypotheses;
  if (n <= 1 || static_cast<int>(observations.size()) < config_.confident_min_inliers) return false;
  return keep_best_fix(
      observations, n - 1, [&](int i) { return other_heading(guess, i + 1, n); },
      config_.confident_max_mean_error,
      [&](const SolveResult& r) {
        return confident(r) && acceptable(r, guess, dt, false);  // the heading is what is in doubt
      });
}

// A frame whose fix from the guess is a wrong matching (residuals the detection noise does not
// explain) may fit from a guess nearby: after a stretch of frames with one landmark or none the
// guess has drifted, and ILM converges to the matching nearest it. Plain ILM recovers there by
// taking the wrong fix and solving the next frame from it; the tracker instead retries from 48
// guesses around its own (0.5 and 1 m away, 8 directions, 3 headings) and takes the fix with the
// lowest residuals that passes every test a first fix would.
bool Tracker::retry_nearby(const std::vector<Observation>& observations, const Pose2& guess, double dt,
                           const Pose2* prior, const Eigen::Matrix3d* prior_covariance) {
  if (!update_.result.ok() || explained_by_noise(update_.result)) return false;
  const double radius = std::min(config_.max_jump, 1.0);
  constexpr double kTurns[3] = {0.0, -0.35, 0.35};
  // Guess i: ring i / 24 + 1 (radius / 2 apart), direction (i % 24) / 3 of 8, turn i % 3.
  const auto nearby = [&](int i) {
    const double a = M_PI / 4.0 * ((i % 24) / 3), r = radius * (i / 24 + 1) / 2.0;
    return Pose2{guess.x + r * std::cos(a), guess.y + r * std::sin(a),
                 wrap_angle(guess.theta + kTurns[i % 3])};
  };
  return keep_best_fix(observations, 48, nearby, update_.result.mean_error, [&](const SolveResult& r) {
    if (!explained_by_noise(r)) return false;
    if (!acceptable(r, guess, dt, prior != nullptr) &&
        !(prior && consistent_with_prior(r, *prior, prior_covariance)))
      return false;
    return r.inliers != 2 || pair_order_is_decided(observations, r, guess, dt, prior != nullptr);
  });
}

// Solves the frame from guess_at(0 .. count - 1) and keeps in update_.result the fix with the lowest
// mean error under `best_error` that `passes` (the first of equal ones). Both result buffers are
// swapped, never copied: no allocation.
template <typename GuessAt, typename Passes>
bool Tracker::keep_best_fix(const std::vector<Observation>& observations, int count, const GuessAt& guess_at,
                            double best_error, const Passes& passes) {
  bool found = false;
  for (int i = 0; i < count; ++i) {
    solver_.solve(observations.data(), static_cast<int>(observations.size()), guess_at(i), retry_scratch_);
    if (!retry_scratch_.ok() || retry_scratch_.mean_error >= best_error || !passes(retry_scratch_)) continue;
    best_error = retry_scratch_.mean_error;
    std::swap(retry_scratch_, update_.result);
    found = true;
  }
  return found;
}

Pose2 Tracker::other_heading(const Pose2& guess, int h, int n) {
  return {guess.x, guess.y, wrap_angle(guess.theta + 2.0 * M_PI * h / n)};
}

bool Tracker::contradicts_team(const Pose2& pose) const {
  if (config_.teammate_clearance <= 0.0 || teammates_.empty()) return false;
  const auto on_a_teammate = [&](const Pose2& p) {
    return std::any_of(teammates_.begin(), teammates_.end(), [&](const Eigen::Vector2d& mate) {
      return (p.translation() - mate).norm() < config_.teammate_clearance;
    });
  };
  // With teammates on both the pose and its mirror the team tells them not apart.
  return on_a_teammate(pose) && !on_a_teammate(mirrored_through_centre(pose));
}

const Candidate& Tracker::choose_candidate(const std::vector<Candidate>& candidates) const {
  // Mirrored candidates cannot be told apart from this frame (paper, "Global Localization": the
  // field is point-symmetric). First what the team shares: two robots do not stand in one place,
  // so a candidate on a teammate's position is out, whatever the last pose says; the game's rule
  // (own half after a penalty) has already removed the other half from the search. Then the one
  // nearer the last known pose is the better bet (a carried or pushed robot rarely lands in the
  // opposite half). Position counts most: a push or a fall turns a robot more than it moves it,
  // and the heading is the part of the last pose that the frames between a kidnap and the lost
  // state corrupt first. Live, a robot pushed 1.9 m and turned by 2.5 rad took fixes of two and
  // three landmarks that turned its pose by 2.8 rad before it counted as lost; at 1 m per radian
  // its mirror then scored 4.10 against the true pose's 4.07 and won on the next frame's noise.
  // The heading still tells the two apart near the centre spot, where their positions are close.
  const auto distance_to_last = [&](const Candidate& c) {
    return position_distance(c.pose, pose_) + kMirrorChoiceHeadingWeight * heading_distance(c.pose, pose_);
  };
  const auto on_a_teammate = [&](const Candidate& c) { return contradicts_team(c.pose); };
  // When every candidate stands on a teammate, the team says nothing that tells them apart.
  const bool team_decides = !std::all_of(candidates.begin(), candidates.end(), on_a_teammate);
  const Candidate* chosen = nullptr;
  for (const Candidate& c : candidates) {
    if (team_decides && on_a_teammate(c)) continue;
    if (!chosen || (has_pose_ && distance_to_last(c) < distance_to_last(*chosen))) chosen = &c;
  }
  return *chosen;
}

void Tracker::relocalize(double t, const std::vector<Observation>& observations, bool anywhere) {
  const int without_odometry = config_.relocalization_min_landmarks_without_odometry;
  GlobalLocalizerResult g =
      anywhere             ? (fused_ || without_odometry < 0 ? global_.localize_anywhere(observations)
                                                             : global_.localize_anywhere(observations, without_odometry))
      : placement_.empty() ? global_.localize_at_start(observations)
                           : global_.localize(observations, placement_, placement_own_half_);
  update_.candidates = g.candidates;
  update_.result = std::move(g.best);
  if (g.status != SolveStatus::Ok && g.status != SolveStatus::Ambiguous) {
    update_.result.status = g.status;
    return;
  }
  const Candidate* chosen = &choose_candidate(g.candidates);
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
  placement_.clear();  // placed and found: from now on the frames' own evidence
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
