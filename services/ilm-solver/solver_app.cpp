#include "solver_app.hpp"

#include <chrono>
#include <cmath>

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
  const double t = dds::to_seconds(sample.stamp());
  std::lock_guard<std::mutex> lock(mutex_);
  // A fused state is a guess for ILM only when it is sharp: ILM converges to the matching nearest
  // its guess, and a vague state (a restarted fusion bridging its outage, a long odometry-only
  // stretch) taken as certain would make the solver confirm it. The tracker's own pose, kept up to
  // date by the frames themselves, is the better guess then.
  const auto& c = sample.covariance();  // row-major 3x3
  const bool sharp = c[0] + c[4] <= 2.0 * kMaxPriorPositionSigma * kMaxPriorPositionSigma &&
                     c[8] <= kMaxPriorHeadingSigma * kMaxPriorHeadingSigma;
  if (sample.localized() && sharp && pose.is_finite() && std::isfinite(t)) {
    prior_ = pose;
    prior_time_ = t;
  } else {
    prior_.reset();
  }
}

void SolverApp::on_landmarks(const msg::Landmarks& sample) {
  if (sample.robot_id() != config_.robot_id) return;  // a teammate's frame
  ++received_;
  const double t = dds::to_seconds(sample.stamp());
  std::lock_guard<std::mutex> lock(mutex_);
  // An unknown landmark enumerator, a non-finite stamp, or a frame older than the last one (stale
  // or reordered): dropped and counted, never solved.
  if (!dds::from_msg(sample, observations_) || !std::isfinite(t) || off_timeline(t)) {
    ++dropped_;
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  // A fused state is the guess only while it is current: when fusion stops (killed, restarting)
  // its last state falls behind the walking robot, and the tracker goes on from its own pose.
  const bool prior_current = prior_ && t - prior_time_ <= kMaxPriorAge;
  const TrackUpdate& u = tracker_.update(t, observations_, prior_current ? &*prior_ : nullptr);
  const double solve_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  // Invalid frames are answered too (with their status) so that a reader can see why; only a
  // valid frame moves the timeline, so a malformed one cannot push it.
  if (u.result.status == SolveStatus::InvalidInput)
    ++dropped_;
  else
    last_frame_time_ = t;
  if (estimates_.write(dds::to_estimate(u.result, config_.robot_id, sample.stamp(), sample.frame_id(),
                                        config_.solver_name, solve_us)))
    ++published_;
}

bool SolverApp::off_timeline(double t) {
  const bool first = last_frame_time_ < 0.0;
  if (first || (t >= last_frame_time_ && t <= last_frame_time_ + kMaxFrameGap)) {
    off_timeline_in_a_row_ = 0;
    return false;
  }
  // A frame older than the last one is stale or reordered; one far ahead carries a bogus stamp
  // (which, if taken, would make every real frame after it look stale). Both are dropped, until
  // the frames keep coming on the other timeline: then the source's clock really moved (a replay
  // restarted, a clock stepped, the camera paused) and its new timeline is taken.
  return ++off_timeline_in_a_row_ < kNewTimelineAfter;
}

void SolverApp::publish_health(msg::HealthState state, const std::string& detail) {
  health_.write(dds::make_health(config_.process_name, config_.robot_id, state, detail,
                                 {received_.load(), published_.load(), dropped_.load()}));
}

}  // namespace ilm
