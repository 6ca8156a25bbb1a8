#include "fusion_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "ilm/dds/control.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/game_state.hpp"

namespace ilm {
namespace {

/// diag(sigma_xy^2, sigma_xy^2, sigma_theta^2)
Eigen::Matrix3d pose_covariance(double sigma_xy, double sigma_theta) {
  return Eigen::Vector3d(sigma_xy * sigma_xy, sigma_xy * sigma_xy, sigma_theta * sigma_theta).asDiagonal();
}

/// [s] steady clock.
double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

FusionHistoryConfig fusion_config(const FusionAppConfig& config) {
  FusionHistoryConfig out;
  out.buffer_seconds = config.buffer_seconds;
  // Odometry at 100 Hz plus estimates from two solvers at up to 75 Hz each, with some slack.
  out.capacity = static_cast<std::size_t>(std::ceil(config.buffer_seconds * 250.0)) + 16;
  return out;
}

}  // namespace

FusionApp::FusionApp(dds::Participant& participant, const LocalizerConfig& localizer,
                     const FusionAppConfig& config, const std::optional<FusionCheckpoint>& checkpoint,
                     double checkpoint_age)
    : config_(config),
      participant_(participant),
      fusion_(make_pose_fusion(localizer, fusion_config(config))),
      odometry_timeout_(localizer.fusion.odometry_timeout),
      health_(participant, config.process_name, config.robot_id),
      swap_keeper_(participant, "control"),
      estimates_(
          participant, "pose_estimate",
          [this](const msg::PoseEstimate& s, const dds::fdds::SampleInfo&) { on_estimate(s); },
          dds::for_robot(config.robot_id)),
      odometry_(
          participant, "odometry",
          [this](const msg::Odometry& s, const dds::fdds::SampleInfo&) { on_odometry(s); },
          dds::for_robot(config.robot_id)),
      control_(
          participant, "control",
          [this](const msg::Control& s, const dds::fdds::SampleInfo&) { on_control(s); },
          dds::for_robot(config.robot_id)),
      game_state_(
          participant, "game_state",
          [this](const msg::GameState& s, const dds::fdds::SampleInfo&) { on_game_state(s); },
          dds::for_robot(config.robot_id)) {
  // First the checkpoint, so that it heads the history: the odometry that arrives from now on is
  // predicted from it (resume_from says why it is placed now, not at its stamp).
  if (checkpoint && checkpoint->robot_id == config_.robot_id) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      resume_from(*checkpoint, checkpoint_age);
    }
    // The operator's swap of this run, kept again: with fusion and a solver restarted together
    // (a crash of the robot's software), the solver must not take over against that choice.
    if (!checkpoint->primary_solver.empty()) {
      msg::Control swap =
          dds::make_control(config_.robot_id, msg::CONTROL_SWAP_SOLVER, Pose2{}, checkpoint->primary_solver);
      swap.stamp(dds::stamp_from_ns(checkpoint->primary_stamp_ns));
      keep_swap(swap);
    }
  }
  // fused_state is transient local: a late-joining reader gets the writer's last sample; a newer
  // state from a previous instance that is still running replaces the checkpoint's.
  previous_.emplace(
      participant, "fused_state",
      [this](const msg::FusedState& s, const dds::fdds::SampleInfo&) { on_previous(s); },
      dds::for_robot(config_.robot_id));
}

bool FusionApp::penalized() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return penalized_;
}

void FusionApp::on_game_state(const msg::GameState& sample) {
  const std::optional<GameView> view = dds::game_view_from_msg(sample);
  if (!view) return;  // nothing heard, a silent GameController, or an enumerator out of range
  std::lock_guard<std::mutex> lock(mutex_);
  const GameReaction reaction = game_reactions_.update(*view);
  if (reaction == GameReaction::None) return;
  spdlog::info("game: {}", to_string(reaction));
  if (reaction == GameReaction::Hold) {
    penalized_ = true;
    return;
  }
  penalized_ = false;
  if (!fusion_->initialized() || !std::isfinite(fusion_->time())) return;  // nothing to forget yet
  forget_pose();
  last_solver_ = "game";
}

void FusionApp::forget_pose() {
  // Forget the pose without leaving it: a covariance this wide is no guess for any solver
  // (dds::usable_prior) and gates no estimate out, so the first global fix is taken.
  const Pose2 pose = fusion_->pose();  // a copy: reset() replaces the state it refers to
  fusion_->reset(pose, pose_covariance(kRelocalizeSigma, M_PI), fusion_->time());
}

void FusionApp::on_control(const msg::Control& sample) {
  if (!dds::control_is_current(sample, dds::now_seconds())) return;
  if (sample.command() == msg::CONTROL_SWAP_SOLVER) {
    keep_swap(sample);
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!fusion_->initialized() || !std::isfinite(fusion_->time())) return;  // nothing to correct yet
  switch (sample.command()) {
    case msg::CONTROL_SET_POSE: {
      const Pose2 pose = dds::from_msg(sample.pose());
      if (!pose.is_finite()) {
        health_.count_dropped();
        return;
      }
      // The operator knows the pose to a few centimetres (placement by hand): the solver's next
      // estimates, made from the same pose, pass the gate.
      fusion_->reset(pose, pose_covariance(kSetPoseSigma, kSetPoseHeadingSigma), fusion_->time());
      last_solver_ = "set-pose";
      break;
    }
    case msg::CONTROL_RELOCALIZE: {
      forget_pose();
      last_solver_ = "relocalize";
      break;
    }
    case msg::CONTROL_SWAP_SOLVER:
      return;  // keep_swap()
  }
  health_.count_received();
}

void FusionApp::keep_swap(const msg::Control& sample) {
  {
    std::lock_guard<std::mutex> lock(swap_mutex_);
    // This writer's own copy comes back to this reader, and so does a previous instance's copy of
    // the command a checkpoint restored: the same stamp and solver. (Not "older than the kept
    // one": the operator's clock may be another host's.)
    if (last_swap_ && last_swap_->stamp() == sample.stamp() && last_swap_->solver() == sample.solver())
      return;
    last_swap_ = sample;
  }
  // Outside the lock: a reader of this process may get the sample on this thread.
  swap_keeper_.write(sample);
}

bool FusionApp::resumed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return resumed_;
}

bool FusionApp::previous_state_pending() const {
  if (!previous_ || previous_->matched() == 0) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  // Also wait for this process's own odometry: the newest previous state taken while odometry
  // flows is placed among it, instead of bridging the discovery gap with one noisy sample.
  return !resumed_ || !odometry_seen_;
}

void FusionApp::close_resume_window() {
  fused_.emplace(participant_, "fused_state");
  {
    std::lock_guard<std::mutex> lock(mutex_);
    resuming_ = false;
  }
  previous_.reset();
}

void FusionApp::resume_from(const FusionCheckpoint& checkpoint, double age) {
  const double grown = std::max(age, 0.0);
  Eigen::Matrix3d covariance = checkpoint.covariance;
  covariance(0, 0) += std::pow(config_.resume_speed * grown, 2);
  covariance(1, 1) += std::pow(config_.resume_speed * grown, 2);
  covariance(2, 2) += std::pow(config_.resume_yaw_rate * grown, 2);
  // Placed now (in the stamps' clock: the checkpoint's stamp plus its age), not at its stamp, and
  // not moved: nobody integrated the odometry in between, and the robot may have turned (the last
  // velocity extrapolated over the outage was measured to do worse than none). Letting the EKF
  // predict over the gap, under a heading variance this large, couples position and heading so
  // much that the next correction pulls the position the wrong way; restored now, the grown
  // covariance stays diagonal and the next estimate simply wins.
  const double now = checkpoint.stamp + grown;
  if (fusion_->restore(std::max(now, fusion_->time()), checkpoint.pose, covariance) != FusionOutcome::Reset)
    return;  // a broken state: refused by the core
  last_solver_ = checkpoint.last_solver;
  last_frame_id_ = checkpoint.last_frame_id;
  resumed_ = true;
  resumed_from_ = "its checkpoint file";
}

std::optional<FusionCheckpoint> FusionApp::checkpoint() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!fusion_->initialized()) return std::nullopt;
  FusionCheckpoint c;
  c.robot_id = config_.robot_id;
  c.stamp = fusion_->time();
  c.written_at = dds::now_seconds();
  c.pose = fusion_->pose();
  c.covariance = fusion_->covariance();
  c.last_solver = last_solver_;
  c.last_frame_id = last_frame_id_;
  std::lock_guard<std::mutex> swap_lock(swap_mutex_);  // after mutex_, as nowhere the other way
  if (last_swap_) {
    c.primary_solver = last_swap_->solver().to_string();
    c.primary_stamp_ns = dds::ns_of(last_swap_->stamp());
  }
  return c;
}

std::optional<TeamPoseState> FusionApp::team_state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (resuming_ || !std::isfinite(fusion_->time())) return std::nullopt;
  TeamPoseState s;
  s.stamp = fusion_->time();
  s.localized = fusion_->initialized();
  if (s.localized) {  // before, pose and covariance carry no meaning
    s.pose = fusion_->pose();
    s.covariance = fusion_->covariance();
  }
  s.active_solver = last_solver_;
  return s;
}

void FusionApp::on_previous(const msg::FusedState& previous) {
  const Pose2 pose = dds::from_msg(previous.pose());
  const Eigen::Matrix3d covariance = dds::covariance_from_msg(previous.covariance());
  const double t = dds::to_seconds(previous.stamp());
  if (!previous.localized()) return;  // a state never localized carries a meaningless pose
  std::lock_guard<std::mutex> lock(mutex_);
  // Placed at its stamp: the odometry fused since this process started is replayed from it. A
  // broken state (NaN, covariance not positive definite) is refused by the core.
  if (!resuming_ || fusion_->restore(t, pose, covariance) != FusionOutcome::Reset) return;
  last_solver_ = previous.last_solver();
  last_estimate_stamp_ = previous.last_estimate_stamp();
  last_frame_id_ = previous.last_frame_id();
  resumed_ = true;
  resumed_from_ = "the previous instance";
}

msg::FusedState FusionApp::fused_state() const {
  msg::FusedState s;
  s.robot_id(config_.robot_id);
  s.stamp(dds::to_stamp(fusion_->time()));
  s.localized(fusion_->initialized());
  s.pose(dds::to_msg(fusion_->pose()));
  s.covariance(dds::covariance_to_msg(fusion_->covariance()));
  s.last_solver(last_solver_);
  s.last_estimate_stamp(last_estimate_stamp_);
  s.last_frame_id(last_frame_id_);
  return s;
}

void FusionApp::on_odometry(const msg::Odometry& sample) {
  health_.count_received();
  msg::FusedState state;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // NaN, implausible velocities, a stamp before the previous sample: dropped, not integrated.
    if (fusion_->add_odometry(dds::to_seconds(sample.stamp()), dds::from_msg(sample)) !=
        FusionOutcome::Predicted) {
      health_.count_dropped();
      return;
    }
    odometry_seen_ = true;
    last_odometry_arrival_ = steady_seconds();
    if (resuming_) return;  // nothing is published in the resume window
    state = fused_state();
  }
  if (fused_->write(state)) health_.count_published();  // exists: resuming_ was false
}

void FusionApp::on_estimate(const msg::PoseEstimate& sample) {
  health_.count_received();
  if (sample.status() != msg::POSE_OK || penalized()) {  // not localized, or carried off the field
    ++ignored_;
    return;
  }
  const double t = dds::to_seconds(sample.stamp());
  msg::FusedState state;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!apply_estimate(t, sample) || resuming_) return;
    state = fused_state();
  }
  // Published at once, not at the next odometry tick: a planner sees the correction (and the
  // monitor measures the frame's latency) without waiting up to one odometry period. The state is
  // stamped with the newest event, usually the odometry sample already published: the same
  // instant, now corrected.
  if (fused_->write(state)) health_.count_published();
}

bool FusionApp::apply_estimate(double t, const msg::PoseEstimate& sample) {
  const Pose2 pose = dds::from_msg(sample.pose());
  const Eigen::Matrix3d covariance = dds::covariance_from_msg(sample.covariance());
  // A relocalized pose is where the robot is now, whatever the state says (it was carried): it
  // replaces the state at its stamp and the odometry since is replayed on it (PoseFusion::restore).
  const FusionOutcome outcome = sample.relocalized() && fusion_->initialized()
                                    ? fusion_->restore(t, pose, covariance)
                                    : fusion_->add_estimate(t, pose, covariance);
  if (sample.relocalized() && (outcome == FusionOutcome::Applied || outcome == FusionOutcome::Reset))
    ++restarts_;
  switch (outcome) {
    case FusionOutcome::Applied:
    case FusionOutcome::Reset:
      ++applied_;
      // After an odometry gap, the first estimate fused with odometry flowing again ends the
      // uncertain time (the covariance grown over the gap let it pass the gate).
      if (steady_seconds() - last_odometry_arrival_ <= odometry_timeout_) odometry_gap_open_ = false;
      // The solvers' hot swap shows here: which solver the fused state follows.
      if (!last_solver_.empty() && last_solver_ != sample.solver().to_string()) ++solver_changes_;
      last_solver_ = sample.solver();
      last_estimate_stamp_ = sample.stamp();
      last_frame_id_ = sample.frame_id();
      return true;
    case FusionOutcome::Gated:  // implausible for the filter (Mahalanobis gate): not an error
      ++gated_;
      return false;
    case FusionOutcome::TooOld:
      ++too_old_;
      health_.count_dropped();
      return false;
    default:  // NaN pose, covariance not positive definite
      health_.count_dropped();
      return false;
  }
}

std::optional<std::string> FusionApp::odometry_problem() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!odometry_seen_) return std::nullopt;  // starting: nothing to hold yet
  const double missing = steady_seconds() - last_odometry_arrival_;
  char text[160];
  if (missing > odometry_timeout_) {
    odometry_gap_open_ = true;
    odometry_gap_s_ = missing;
    std::snprintf(text, sizeof text, "no odometry for %.1f s: pose held, covariance growing", missing);
    return std::string(text);
  }
  if (!odometry_gap_open_) return std::nullopt;
  std::snprintf(text, sizeof text, "odometry back after a %.1f s gap: waiting for a pose estimate",
                odometry_gap_s_);
  return std::string(text);
}

void FusionApp::publish_health(msg::HealthState state, const std::string& detail) {
  std::string resumed, solver;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (resumed_) resumed = ", resumed from " + resumed_from_;
    if (penalized_) resumed += ", penalized: holding the pose";
    solver = ", solver " + (last_solver_.empty() ? std::string("none") : last_solver_) + " (" +
             std::to_string(solver_changes_) + " changes)";
  }
  const std::string text = detail + resumed + solver + ": applied " + std::to_string(applied_) + ", gated " +
                           std::to_string(gated_) + ", not ok " + std::to_string(ignored_) + ", too old " +
                           std::to_string(too_old_) + ", restarted from relocalized " +
                           std::to_string(restarts_);
  health_.publish(state, text);
}

}  // namespace ilm
