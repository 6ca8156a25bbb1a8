#include "solver_node.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

#include "ilm/core/estimation/ilm_config.hpp"
#include "ilm/core/team/standing_teammates.hpp"
#include "ilm/dds/control.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/game_state.hpp"

namespace ilm {

SolverNode::SolverNode(dds::Participant& participant, SolverAlgorithm& algorithm,
                       const SolverIdentity& identity, const TrackerConfig& prior_limits,
                       const SolverGameSetup& game)
    : identity_(identity),
      prior_limits_(prior_limits),
      game_(game),
      algorithm_(algorithm),
      ownership_(identity.solver_name, identity.strength),
      health_(participant, identity.process_name, identity.robot_id),
      estimates_(participant, "pose_estimate",
                 [this](dds::fdds::DataWriterQos& qos) { ownership_.configure(qos); }),
      switcher_(ownership_, estimates_.entity()),
      team_(identity.team.empty()
                ? nullptr
                : std::make_unique<dds::TeammatePoses>(participant, identity.team, identity.robot_id)),
      fused_(
          participant, "fused_state",
          [this](const msg::FusedState& s, const dds::fdds::SampleInfo&) { on_fused_state(s); },
          dds::newest_of_robot("fused_state_latest", identity.robot_id)),
      landmarks_(
          participant, "landmarks",
          [this](const msg::Landmarks& s, const dds::fdds::SampleInfo&) { on_landmarks(s); },
          dds::for_robot(identity.robot_id)),
      control_(
          participant, "control",
          [this](const msg::Control& s, const dds::fdds::SampleInfo&) { on_control(s); },
          dds::for_robot(identity.robot_id)),
      game_state_(
          participant, "game_state",
          [this](const msg::GameState& s, const dds::fdds::SampleInfo&) { on_game_state(s); },
          dds::for_robot(identity.robot_id)),
      watch_(participant, identity.robot_id, identity.solver_name, [this] { on_primary_lost(); }) {
  // As many as a frame may hold by default: a usual frame allocates nothing.
  observations_.reserve(static_cast<std::size_t>(IlmConfig{}.max_observations));
}

void SolverNode::on_fused_state(const msg::FusedState& sample) {
  // Only a localized, sharp state is a guess (fused_prior.hpp says why).
  const std::optional<dds::FusedPrior> prior = dds::usable_prior(sample, prior_limits_);
  std::lock_guard<std::mutex> lock(mutex_);
  prior_ = prior;
}

const dds::FusedPrior* SolverNode::usable_prior_at(double t) const {
  // A fused state is the guess only while it is current: when fusion stops (killed, restarting)
  // its last state falls behind the walking robot, and the algorithm goes on from its own pose.
  return prior_ && prior_->current_at(t) && t >= ignore_prior_until_ ? &*prior_ : nullptr;
}

void SolverNode::on_landmarks(const msg::Landmarks& sample) {
  health_.count_received();
  const double t = dds::to_seconds(sample.stamp());
  std::lock_guard<std::mutex> lock(mutex_);
  // An unknown landmark enumerator, a non-finite stamp, or a frame older than the last one (stale
  // or reordered): dropped and counted, never solved.
  if (!dds::from_msg(sample, observations_) || !std::isfinite(t) || timeline_.off(t)) {
    health_.count_dropped();
    return;
  }
  const SolverFrame frame{
      t, observations_, sample, identity_.robot_id, identity_.solver_name, std::chrono::steady_clock::now()};
  if (team_) algorithm_.set_teammates(standing_teammates(team_->latest()));
  const SolverAnswer answer = algorithm_.solve(frame, usable_prior_at(t));
  if (answer.invalid_input) {
    health_.count_dropped();
  } else {
    timeline_.take(t);
    last_frame_stamp_ = t;
  }
  publish(answer.estimate);
}

void SolverNode::on_control(const msg::Control& sample) {
  if (!dds::control_is_current(sample, dds::now_seconds())) return;
  std::lock_guard<std::mutex> lock(mutex_);
  switch (sample.command()) {
    case msg::CONTROL_SWAP_SOLVER:
      switcher_.request(sample.solver().to_string());  // set_qos, on the switcher's thread
      return;
    case msg::CONTROL_SET_POSE: {
      const Pose2 pose = dds::from_msg(sample.pose());
      if (!pose.is_finite()) return;
      algorithm_.set_pose(pose, last_frame_stamp_);
      spdlog::info("pose set to ({:.2f}, {:.2f}, {:.2f})", pose.x, pose.y, pose.theta);
      break;
    }
    case msg::CONTROL_RELOCALIZE:
      algorithm_.relocalize();
      spdlog::info("relocalizing");
      break;
    default:
      return;  // not a command of this IDL's version
  }
  ignore_fused_prior();  // it still holds the pose the operator corrected
}

void SolverNode::ignore_fused_prior() {
  if (algorithm_.forgets_prior_on_command()) prior_.reset();
  ignore_prior_until_ = last_frame_stamp_ + kIgnorePriorAfterCommand;
}

void SolverNode::on_game_state(const msg::GameState& sample) {
  const std::optional<GameView> view = dds::game_view_from_msg(sample);
  if (!view) return;  // nothing heard yet, a silent GameController, or an enumerator out of range
  std::lock_guard<std::mutex> lock(mutex_);
  const GameReaction reaction = reactions_.update(*view);
  const std::optional<Placement> placement = placement_for(reaction, game_.dimensions, game_.placements);
  if (!placement) return;
  spdlog::info("game: {}", to_string(reaction));
  if (placement->hold) {
    algorithm_.hold();
    return;
  }
  algorithm_.place(placement->hypotheses, placement->own_half_only);
  ignore_fused_prior();  // it still holds where the robot was before it was put somewhere
}

void SolverNode::publish(const msg::PoseEstimate& estimate) {
  if (estimates_.write(estimate)) health_.count_published();
  last_estimate_.sent(estimate);
}

void SolverNode::on_primary_lost() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (const msg::PoseEstimate* estimate = last_estimate_.take_for_resend())
    if (estimates_.write(*estimate)) health_.count_published();
}

int SolverNode::strength() const {
  return ownership_.strength();
}

void SolverNode::publish_health(msg::HealthState state, const std::string& detail) {
  health_.publish(state, detail + ", ownership strength " + std::to_string(strength()),
                  algorithm_.dropped_inputs());
}

}  // namespace ilm
