#include "solver_app.hpp"

#include <chrono>

#include "ilm/dds/convert.hpp"
#include "ilm/dds/health.hpp"

namespace ilm {

SolverApp::SolverApp(dds::Participant& participant, const FieldMap& map, const IlmConfig& solver_config,
                     const TrackerConfig& tracker_config, const SolverAppConfig& config)
    : config_(config),
      tracker_(map, solver_config, tracker_config),
      estimates_(participant, "pose_estimate"),
      health_(participant, "health"),
      fused_(participant, "fused_state",
             [this](const msg::FusedState& s, const dds::fdds::SampleInfo&) { on_fused_state(s); }),
      landmarks_(participant, "landmarks",
                 [this](const msg::Landmarks& s, const dds::fdds::SampleInfo&) { on_landmarks(s); }) {
  observations_.reserve(static_cast<std::size_t>(solver_config.max_observations));
}

void SolverApp::on_fused_state(const msg::FusedState& sample) {
  if (sample.robot_id() != config_.robot_id) return;  // a teammate's state
  const Pose2 pose = dds::from_msg(sample.pose());
  std::lock_guard<std::mutex> lock(mutex_);
  if (sample.localized() && pose.is_finite())
    prior_ = pose;
  else
    prior_.reset();
}

void SolverApp::on_landmarks(const msg::Landmarks& sample) {
  if (sample.robot_id() != config_.robot_id) return;  // a teammate's frame
  ++received_;
  const double t = dds::to_seconds(sample.stamp());
  std::lock_guard<std::mutex> lock(mutex_);
  // An unknown landmark enumerator, or a frame older than the last one (stale or reordered):
  // dropped and counted, never solved.
  if (!dds::from_msg(sample, observations_) || t < last_frame_time_) {
    ++dropped_;
    return;
  }
  last_frame_time_ = t;
  const auto start = std::chrono::steady_clock::now();
  const TrackUpdate& u = tracker_.update(t, observations_, prior_ ? &*prior_ : nullptr);
  const double solve_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  // Invalid frames are answered too (with their status) so that a reader can see why.
  if (u.result.status == SolveStatus::InvalidInput) ++dropped_;
  if (estimates_.write(dds::to_estimate(u.result, config_.robot_id, sample.stamp(), sample.frame_id(),
                                        config_.solver_name, solve_us)))
    ++published_;
}

void SolverApp::publish_health(msg::HealthState state, const std::string& detail) {
  health_.write(dds::make_health(config_.process_name, config_.robot_id, state, detail,
                                 {received_.load(), published_.load(), dropped_.load()}));
}

}  // namespace ilm
