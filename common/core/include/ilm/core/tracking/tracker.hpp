#pragma once
// Frame-to-frame localization as the paper's framework runs it (paper, "Localization Framework"):
// global localization from the start hypotheses, then ILM with the previous pose as the guess.
// A frame whose estimate is implausible (an error status, or a jump the robot cannot have made
// since the last accepted frame) is rejected; after `lost_after_rejections` rejections in a row the
// tracker is Lost and relocalizes over the whole field. Taking every estimate as the next prior
// loses the robot for good after a few bad frames (plain mode, TrackerConfig::enabled = false;
// tests/unit/test_tracker_sweep.cpp compares the two, docs/tracker-sweep.md has the figures).

#include <optional>
#include <vector>

#include "ilm/core/tracking/global_localizer.hpp"
#include "ilm/core/tracking/single_landmark_fix.hpp"

namespace ilm {

struct TrackerConfig {
  /// false: plain mode, the paper's framework and nothing else (paper, "Localization Framework"):
  /// global localization from the start hypotheses, then every frame's ILM fix (with its outlier
  /// dropping) is taken and is the next frame's guess. No gates, no lost state, no retries. Kept
  /// runnable so that every rule below can be compared with the method it wraps.
  bool enabled = true;
  /// [m] the detector's noise, as half the width of a uniform error on each body-frame coordinate
  /// (the paper's simulation, "Simulation": +-0.5 m). A fact about the robot's vision: the residual
  /// test below derives from it what a correct fix's residuals look like.
  double detection_noise = 0.5;
  /// A fix whose mean residual exceeds residual_noise_factor * detection_noise * sqrt(2/3) (the RMS
  /// length of that noise in 2-D) plus residual_floor is not what the noise explains: a wrong
  /// matching. With the paper's noise the bound (0.87 m) is above the solver's max_mean_error and
  /// never acts; with a precise detector it rejects wrong matchings that the solver's fixed 0.6 m lets
  /// through (a noiseless frame fitting 5 of 6 landmarks 0.31 m off on average).
  double residual_noise_factor = 2.0;
  double residual_floor = 0.05;   ///< [m] numerical and placement error of an exact detector
  int lost_after_rejections = 8;  ///< consecutive rejected frames before the robot counts as lost
  double max_speed = 2.0;         ///< [m/s] faster apparent motion is a wrong estimate
  double max_turn_rate = 6.0;     ///< [rad/s]
  /// [m] allowance on top of max_speed * dt for the estimate's own error, plus 2 * detection_noise
  /// (the fix and the reference each carry the detector's noise)
  double jump_margin = 0.6;
  double max_jump = 3.0;        ///< [m] cap on the allowance after a long time without a fix
  double heading_margin = 0.5;  ///< [rad]
  /// With a fused prior, a fix beyond the margins above is still taken when its squared
  /// Mahalanobis distance from the prior, under the fix's own covariance, is at most this (3 dof;
  /// 16.27 is the 0.999 quantile, the EKF's gate). A frame of far landmarks on one side fixes the
  /// pose poorly along one direction: its fix may land 1 m off, its covariance says so, and the
  /// filter gives it that little weight; rejecting it threw the frame's information away.
  /// 0 = the margins only.
  double prior_gate = 16.27;
  /// A fused state is a prior (ilm-solver's guess, ilm-amcl's restart) only while it is sharp and
  /// current: ILM converges to the matching nearest its guess, so a vague state (a restarted
  /// fusion bridging its outage, a long odometry-only stretch) taken as certain would make the
  /// solver confirm it, and a stale one lags a walking robot. The tracker's own pose, kept up to
  /// date by the frames themselves, is the better guess then.
  double prior_max_age = 0.3;             ///< [s] of its stamp against the frame's
  double prior_max_position_sigma = 0.5;  ///< [m] RMS of the x and y sigmas
  double prior_max_heading_sigma = 0.5;   ///< [rad]
  bool relocalize_anywhere = true;        ///< when lost, search the whole field (else the start poses)
  /// A pose found by the whole-field search is taken only after this many consecutive frames
  /// (the first included) agree with it: one noisy frame with a false detection can fit a wrong
  /// place, the same wrong place rarely fits the frames that follow.
  int relocalization_confirmations = 3;
  /// Without odometry (no fused prior was ever given), a whole-field relocalization takes a
  /// solution of more than this many matches instead of global.min_landmarks_exclusive (the
  /// paper's five): a camera that sees 0-4 landmarks a frame rarely shows six, so a lost tracker
  /// stayed lost where plain ILM, following its wrong fixes, found the robot again by chance; the
  /// confirmations above keep a wrong place out. With odometry a relocalized pose restarts fusion,
  /// and fewer matches there took wrong places (docs/tracker-sweep.md). < 0: the global one.
  int relocalization_min_landmarks_without_odometry = 3;
  /// When a frame does not fit from the last pose, retry from the last position with this many
  /// headings: a robot that turned while it saw too little is still where it was, facing elsewhere.
  int heading_hypotheses = 8;
  /// [s] without a fused prior, after this long without a fix the robot may face anywhere: the fix
  /// from the held heading competes with those from the other heading_hypotheses, the lowest error
  /// wins (after ilm-sim stopped 3 s, a robot that had turned at a corner got a fix 2.8 m off from
  /// its held heading, consistent frame after frame, and was never back); over an acceptable fix
  /// from the held heading only with more matches or a confident fix. 0 = never.
  double search_headings_after_gap = 1.5;
  /// A "confident" fix, required for a retried heading and for a local fix while lost (when the
  /// motion limit is off): at least this many matches ...
  int confident_min_inliers = 5;
  double confident_max_mean_error = 0.35;  ///< [m] ... and a mean error under this
  /// [m] two robots' centres are never closer than this: a relocalization candidate within it of
  /// a teammate's shared position (set_teammates()) contradicts the team and loses against its
  /// mirror. Kept below a humanoid's body width (KidSize robots are about 0.3 m across), so that a
  /// robot truly beside a teammate is not pushed to its mirror by the teammate's own error; 0 = off.
  double teammate_clearance = 0.3;
  /// With a fused prior, a frame of one landmark gives a position fix (single_landmark_fix.hpp).
  SingleLandmarkConfig single_landmark;
  GlobalLocalizerConfig global;
};

enum class TrackState { Initializing, Tracking, Lost };
std::string_view to_string(TrackState state);

struct TrackUpdate {
  SolveResult result;                           ///< what the frame gave (status Ok only when accepted)
  TrackState state = TrackState::Initializing;  ///< after this frame
  bool accepted = false;                        ///< the frame's pose became the tracker's pose
  bool relocalized = false;                     ///< the pose came from global localization
  bool implausible_jump = false;
  std::vector<Candidate> candidates;  ///< global localization candidates (Ambiguous)
};

class Tracker {
 public:
  Tracker(const FieldMap& map, const IlmConfig& solver_config, const TrackerConfig& config);

  /// Skips global localization: the robot is known to be at `pose`.
  void set_pose(const Pose2& pose, double t);
  /// The game put the robot at one of `hypotheses` (ilm/core/game/game_reactions.hpp: the start of
  /// a half, back from a penalty, a shoot-out shot): the tracker forgets its pose and localizes the
  /// next frames by global localization from these alone, and with `own_half_only` takes no
  /// solution beyond the own half (the mirror of a re-entry pose lies in the opponent's half, so
  /// the search cannot take it). Ends a hold().
  void place(std::vector<Pose2> hypotheses, bool own_half_only);
  /// Penalized and carried off the field: frames are not used (they show the touch line from the
  /// referee's hands) until the next place().
  void hold();
  bool held() const { return held_; }
  /// Where the robot's teammates stand, as they share it (team/pose; the caller passes only sharp,
  /// fresh ones: ilm/core/team/standing_teammates.hpp). Kept until the next call. A fix or a
  /// relocalization candidate on a teammate's spot, while the spot's mirror is free, is out: two
  /// robots do not stand in one place. The rule trusts the teammate: one that took its own mirror
  /// and shares it sharp, on this robot's true spot, would push this robot to its mirror as well.
  void set_teammates(std::vector<Eigen::Vector2d> positions) { teammates_ = std::move(positions); }
  /// Localizes the frame observed at time t [s]. The guess is the last accepted pose, or `prior`
  /// when given (a fused state that already includes the motion since then, paper "Filtering"),
  /// with its covariance when known: a fix is then judged against both uncertainties, as the
  /// filter will judge it (without it, against the fix's alone).
  const TrackUpdate& update(double t, const std::vector<Observation>& observations,
                            const Pose2* prior = nullptr, const Eigen::Matrix3d* prior_covariance = nullptr);

  TrackState state() const { return state_; }
  /// The last accepted pose (nullopt before the first).
  std::optional<Pose2> pose() const { return has_pose_ ? std::optional<Pose2>(pose_) : std::nullopt; }

 private:
  void track(double t, const std::vector<Observation>& observations, const Pose2* prior,
             const Eigen::Matrix3d* prior_covariance);
  void track_plain(const std::vector<Observation>& observations, const Pose2* prior, double t);
  bool explained_by_noise(const SolveResult& result) const;
  /// True while the last accepted pose's heading still tells a pose from its mirror (tracker.cpp).
  bool held_heading_is_valid(double dt) const;
  void relocalize(double t, const std::vector<Observation>& observations, bool anywhere);
  bool confident(const SolveResult& result) const;
  /// `reference_is_prior`: the reference is a current fused prior, not the last accepted pose.
  bool acceptable(const SolveResult& result, const Pose2& reference, double dt,
                  bool reference_is_prior) const;
  bool mirror_is_nearer(const Pose2& pose, const Pose2& reference, bool use_heading) const;
  /// A teammate stands within teammate_clearance of `pose` and none of its mirror (set_teammates()).
  bool contradicts_team(const Pose2& pose) const;
  /// Which of global localization's candidates to take (relocalize()).
  const Candidate& choose_candidate(const std::vector<Candidate>& candidates) const;
  /// The motion tests of acceptable(): the mirror, the jump and the turn since the reference.
  bool plausible_motion(const Pose2& pose, const Pose2& reference, double dt, bool reference_is_prior) const;
  bool consistent_with_prior(const SolveResult& result, const Pose2& prior,
                             const Eigen::Matrix3d* prior_covariance) const;
  /// Without a prior: a fix the last accepted pose rejects that the one before it explains
  /// (the last one was the noisy outlier; tracker.cpp).
  bool plausible_after_outlier(const SolveResult& result, double t) const;
  /// A two-match fix of two landmarks of one type: true when the reference rules out matching them
  /// the other way round (that pose would not be acceptable()).
  bool pair_order_is_decided(const std::vector<Observation>& observations, const SolveResult& result,
                             const Pose2& reference, double dt, bool reference_is_prior) const;
  bool retry_headings(const std::vector<Observation>& observations, const Pose2& guess, double dt);
  void best_of_headings(const std::vector<Observation>& observations, const Pose2& guess, double dt);
  template <typename GuessAt, typename Passes>
  bool keep_best_fix(const std::vector<Observation>& observations, int count, const GuessAt& guess_at,
                     double best_error, const Passes& passes);
  /// `guess` turned by h / n of a full turn.
  static Pose2 other_heading(const Pose2& guess, int h, int n);
  bool retry_nearby(const std::vector<Observation>& observations, const Pose2& guess, double dt,
                    const Pose2* prior, const Eigen::Matrix3d* prior_covariance);
  void accept(double t, bool clears_rejections = true);
  void confirm_pending(double t, const std::vector<Observation>& observations);

  IterativeSolver solver_;
  GlobalLocalizer global_;
  TrackerConfig config_;
  TrackState state_ = TrackState::Initializing;
  bool has_pose_ = false;
  Pose2 pose_;
  double pose_time_ = 0.0;
  // The accepted pose before pose_ (see plausible_after_outlier()).
  bool has_previous_pose_ = false;
  Pose2 previous_pose_;
  double previous_pose_time_ = 0.0;
  int rejections_ = 0;
  // A relocalization waiting for confirmation (TrackerConfig::relocalization_confirmations).
  bool pending_ = false;
  Pose2 pending_pose_;
  double pending_time_ = 0.0;
  int pending_count_ = 0;
  // Where the game put the robot (place()): the hypotheses of the next global localization.
  std::vector<Pose2> placement_;
  bool placement_own_half_ = false;
  bool held_ = false;
  bool fused_ = false;                      // a fused prior was given once: the robot has odometry
  std::vector<Eigen::Vector2d> teammates_;  // set_teammates()
  TrackUpdate update_;
  SolveResult retry_scratch_;
};

}  // namespace ilm
