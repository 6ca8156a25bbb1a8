#include "solver_app.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

#include "ilm/dds/control.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/health.hpp"

namespace ilm {

SolverApp::SolverApp(dds::Participant& participant, const FieldMap& map, const IlmConfig& solver_config,
                     const TrackerConfig& tracker_config, const SolverAppConfig& config)
    : config_(config),
      map_(map),
      solver_config_(solver_config),
      tracker_config_(tracker_config),
      tracker_(std::in_place, map, solver_config, tracker_config),
      ownership_(config.solver_name, config.strength),
      estimates_(participant, "pose_estimate",
                 [this](dds::fdds::DataWriterQos& qos) { ownership_.configure(qos); }),
      health_(participant, "health"),
      switcher_(ownership_, estimates_.get()),
      fused_(participant, "fused_state",
             [this](const msg::FusedState& s, const dds::fdds::SampleInfo&) { on_fused_state(s); }),
      landmarks_(participant, "landmarks",
                 [this](const msg::Landmarks& s, const dds::fdds::SampleInfo&) { on_landmarks(s); }),
      control_(participant, "control",
               [this](const msg::Control& s, const dds::fdds::SampleInfo&) { on_control(s); }),
      watch_(participant, config.robot_id, config.solver_name, [this] { on_primary_lost(); }) {
  observations_.reserve(static_cast<std::size_t>(solver_config.max_observations));
}

void SolverApp::on_fused_state(const msg::FusedState& sample) {
  if (sample.robot_id() != config_.robot_id) return;  // a teammate's state
  // Only a localized, sharp state is a guess (fused_prior.hpp says why).
  const std::optional<dds::FusedPrior> prior = dds::usable_prior(sample);
  std::lock_guard<std::mutex> lock(mutex_);
  prior_ = prior;
}

void SolverApp::on_landmarks(const msg::Landmarks& sample) {
  if (sample.robot_id() != config_.robot_id) return;  // a teammate's frame
  ++received_;
  const double t = dds::to_seconds(sample.stamp());
  std::lock_guard<std::mutex> lock(mutex_);
  // An unknown landmark enumerator, a non-finite stamp, or a frame older than the last one (stale
  // or reordered): dropped and counted, never solved.
  if (!dds::from_msg(sample, observations_) || !std::isfinite(t) || timeline_.off(t)) {
    ++dropped_;
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  // A fused state is the guess only while it is current: when fusion stops (killed, restarting)
  // its last state falls behind the walking robot, and the tracker goes on from its own pose.
  const bool prior_current = prior_ && prior_->current_at(t) && t >= ignore_prior_until_;
  const TrackUpdate& u = tracker_->update(t, observations_, prior_current ? &prior_->pose : nullptr);
  const double solve_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  // Invalid frames are answered too (with their status) so that a reader can see why; only a
  // valid frame moves the timeline, so a malformed one cannot push it.
  if (u.result.status == SolveStatus::InvalidInput) {
    ++dropped_;
  } else {
    timeline_.take(t);
    last_frame_stamp_ = t;
  }
  publish(dds::to_estimate(u.result, config_.robot_id, sample.stamp(), sample.frame_id(), config_.solver_name,
                           solve_us));
}

void SolverApp::on_control(const msg::Control& sample) {
  if (sample.robot_id() != config_.robot_id || !dds::control_is_current(sample, dds::now_seconds())) return;
  std::lock_guard<std::mutex> lock(mutex_);
  switch (sample.command()) {
    case msg::CONTROL_SWAP_SOLVER:
      switcher_.request(sample.solver().to_string());  // set_qos, on the switcher's thread
      break;
    case msg::CONTROL_SET_POSE: {
      const Pose2 pose = dds::from_msg(sample.pose());
      if (!pose.is_finite()) return;
      tracker_->set_pose(pose, last_frame_stamp_);
      // The fused state still holds the pose the operator corrected: not a guess for a while.
      prior_.reset();
      ignore_prior_until_ = last_frame_stamp_ + kIgnorePriorAfterRelocalize;
      spdlog::info("pose set to ({:.2f}, {:.2f}, {:.2f})", pose.x, pose.y, pose.theta);
      break;
    }
    case msg::CONTROL_RELOCALIZE:
      tracker_.emplace(map_, solver_config_, tracker_config_);  // global localization again
      prior_.reset();
      ignore_prior_until_ = last_frame_stamp_ + kIgnorePriorAfterRelocalize;
      spdlog::info("relocalizing");
      break;
  }
}

void SolverApp::publish(const msg::PoseEstimate& estimate) {
  if (estimates_.write(estimate)) ++published_;
  last_estimate_.sent(estimate);
}

void SolverApp::on_primary_lost() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (const msg::PoseEstimate* estimate = last_estimate_.take_for_resend())
    if (estimates_.write(*estimate)) ++published_;
}

int SolverApp::strength() const {
  return ownership_.strength();
}

void SolverApp::publish_health(msg::HealthState state, const std::string& detail) {
  health_.write(dds::make_health(config_.process_name, config_.robot_id, state,
                                 detail + ", ownership strength " + std::to_string(strength()),
                                 {received_.load(), published_.load(), dropped_.load()}));
}

}  // namespace ilm
