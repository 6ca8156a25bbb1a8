#pragma once
// ilm-fusion's DDS side: `odometry` and `pose_estimate` in, through the core's PoseFusion that the
// config's `fusion.filter` selects (EkfFusion: the EKF on the paper's motion model, "Filtering";
// ParticleFusion: the particle filter; both replay late estimates), `fused_state` out on
// every odometry sample and after every fused estimate, `health` on request. Everything that arrives is
// checked by the core; malformed, stale and out-of-buffer samples are dropped and counted, never fused.

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "ilm/config/localizer_config.hpp"
#include "ilm/core/fusion/pose_fusion.hpp"
#include "ilm/core/game/game_reactions.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/health_reporter.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "state_file.hpp"
#include "team_sharing.hpp"

namespace ilm {

struct FusionAppConfig {
  std::string robot_id = "robot1";
  std::string process_name = "ilm-fusion";
  double buffer_seconds = 2.0;  ///< [s] odometry history for replaying late estimates
  /// While a restarted instance was not running the robot may have walked: a checkpoint's
  /// covariance grows by (speed * age)^2 and (yaw rate * age)^2 so that the solver's next estimate
  /// passes the Mahalanobis gate. A humanoid walks below 0.5 m/s and turns below 1.5 rad/s.
  double resume_speed = 0.5;     ///< [m/s]
  double resume_yaw_rate = 1.5;  ///< [rad/s]
};

class FusionApp {
 public:
  /// Starts in the resume window: it reads the transient-local `fused_state` of its robot (the
  /// last sample of a previous instance, while that one's writer still holds it) and fuses
  /// odometry, but has no fused_state writer yet, so that it cannot read its own samples.
  /// `checkpoint`, the file a killed instance left (`checkpoint_age` seconds old), is the starting
  /// state, its covariance grown for the time nobody fused; a newer state of a still-running
  /// previous instance, if one arrives in the resume window, replaces it.
  /// The filter is `localizer.fusion.filter` with its settings (ekf: or fusion.particle:).
  FusionApp(dds::Participant& participant, const LocalizerConfig& localizer, const FusionAppConfig& config,
            const std::optional<FusionCheckpoint>& checkpoint = std::nullopt, double checkpoint_age = 0.0);
  /// True while the resume window should stay open: a fused_state writer (a previous instance) is
  /// matched, but its state has not arrived yet, or this process's odometry has not.
  bool previous_state_pending() const;
  /// Ends the resume window: from here on, fused_state is published and no longer read.
  void close_resume_window();
  /// The current state for the checkpoint file; nullopt until the filter is localized.
  std::optional<FusionCheckpoint> checkpoint() const;
  /// The state of the last fused_state (team/pose, team_sharing.hpp); nullopt in the resume
  /// window and before the first odometry. Not localized yet: `localized` false.
  std::optional<TeamPoseState> team_state() const;

  /// Publishes this process's `health` sample (counters since start).
  void publish_health(msg::HealthState state, const std::string& detail);
  /// Why the fused state is uncertain, for a HEALTH_DEGRADED `health`: no odometry fused for
  /// longer than fusion.odometry_timeout (steady clock: the stamps stop too when the source
  /// stalls), or, after such a gap, no estimate fused yet; nullopt when neither.
  std::optional<std::string> odometry_problem() const;

  /// True when the state came from a previous instance (its DDS sample or its checkpoint file).
  bool resumed() const;
  unsigned long long published() const { return health_.published(); }

 private:
  void on_previous(const msg::FusedState& previous);
  void resume_from(const FusionCheckpoint& checkpoint, double age);  // with mutex_ held
  void on_odometry(const msg::Odometry& sample);
  void on_estimate(const msg::PoseEstimate& sample);
  /// CONTROL_SET_POSE and CONTROL_RELOCALIZE act on fusion as on the solvers, or the
  /// fused state would undo them: a set pose far from it would be gated out as implausible, and a
  /// relocalizing solver would take the old, sharp fused state as its guess again.
  void on_control(const msg::Control& sample);
  /// The GameController (ilm-gamecontroller, ilm/core/game): penalized and carried, fusion holds
  /// the pose, takes no estimate and says `penalized` in health; when the game puts the robot back
  /// (re-entry, a half's start, a shoot-out) it forgets the pose as on CONTROL_RELOCALIZE, so the
  /// solver's first fix from the rules' poses is taken, not gated out as a jump.
  void on_game_state(const msg::GameState& sample);
  bool penalized() const;
  /// CONTROL_RELOCALIZE and a game placement: the pose stays, its covariance grows so wide that the
  /// next fix is taken wherever it is. With mutex_ held, fusion initialized.
  void forget_pose();
  /// Writes a new swap command again as this process's own, durable sample (swap_keeper_).
  void keep_swap(const msg::Control& sample);
  /// Fuses one estimate and counts its outcome; true when the state changed. With mutex_ held.
  bool apply_estimate(double t, const msg::PoseEstimate& sample);
  msg::FusedState fused_state() const;  // with mutex_ held

  static constexpr double kSetPoseSigma = 0.1;         ///< [m]
  static constexpr double kSetPoseHeadingSigma = 0.1;  ///< [rad]
  static constexpr double kRelocalizeSigma = 5.0;      ///< [m]

  FusionAppConfig config_;
  dds::Participant& participant_;
  mutable std::mutex mutex_;  // guards fusion_ and the last-estimate fields (two listener threads)
  std::unique_ptr<PoseFusion> fusion_;
  std::string last_solver_;                ///< solver of the last applied estimate (pose_estimate.solver)
  unsigned long long solver_changes_ = 0;  ///< times the applied estimates changed solver
  msg::TimeStamp last_estimate_stamp_;
  unsigned long long last_frame_id_ = 0;
  bool resuming_ = true;
  bool resumed_ = false;
  std::string resumed_from_;  ///< where the resumed state came from, for health
  bool odometry_seen_ = false;
  GameReactions game_reactions_;
  bool penalized_ = false;  ///< held by the game (on_game_state)
  // The odometry timeout (health): the last odometry fused [s, steady clock], whether a gap
  // longer than the timeout began and no estimate was fused since odometry came back, its length.
  double odometry_timeout_;
  double last_odometry_arrival_ = 0.0;
  mutable bool odometry_gap_open_ = false;
  mutable double odometry_gap_s_ = 0.0;
  std::atomic<unsigned long long> applied_{0}, gated_{0}, ignored_{0}, too_old_{0};
  std::atomic<unsigned long long> restarts_{0};  ///< relocalized estimates the state restarted from
  // Created when the resume window closes, so that the window's reader only matches other writers.
  std::optional<dds::Writer<msg::FusedState, msg::FusedStatePubSubType>> fused_;
  dds::HealthReporter health_;
  /// The operator's last CONTROL_SWAP_SOLVER, kept on `control` (transient local) by this
  /// long-lived process: the command's own sample dies with ilm-ctl, so a solver started later
  /// would not know it, and a restarted ILM solver would take over against the operator's choice.
  dds::Writer<msg::Control, msg::ControlPubSubType> swap_keeper_;
  mutable std::mutex swap_mutex_;
  std::optional<msg::Control> last_swap_;
  // Readers last: they are destroyed first, so no callback runs into a half-destroyed app.
  dds::Reader<msg::PoseEstimate, msg::PoseEstimatePubSubType> estimates_;
  dds::Reader<msg::Odometry, msg::OdometryPubSubType> odometry_;
  std::optional<dds::Reader<msg::FusedState, msg::FusedStatePubSubType>> previous_;
  dds::Reader<msg::Control, msg::ControlPubSubType> control_;
  dds::Reader<msg::GameState, msg::GameStatePubSubType> game_state_;
};

}  // namespace ilm
