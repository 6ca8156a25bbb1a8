#include "fusion_app.hpp"

#include <cmath>

#include "ilm/dds/convert.hpp"
#include "ilm/dds/health.hpp"

namespace ilm {
namespace {

Eigen::Matrix3d from_msg(const std::array<double, 9>& row_major) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = row_major[static_cast<std::size_t>(3 * r + c)];
  return m;
}

std::array<double, 9> to_msg(const Eigen::Matrix3d& m) {
  std::array<double, 9> row_major{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) row_major[static_cast<std::size_t>(3 * r + c)] = m(r, c);
  return row_major;
}

DelayedFusionConfig fusion_config(const FusionAppConfig& config) {
  DelayedFusionConfig out;
  out.buffer_seconds = config.buffer_seconds;
  // Odometry at 100 Hz plus estimates from two solvers at up to 75 Hz each, with some slack.
  out.capacity = static_cast<std::size_t>(std::ceil(config.buffer_seconds * 250.0)) + 16;
  return out;
}

}  // namespace

FusionApp::FusionApp(dds::Participant& participant, const EkfConfig& ekf_config,
                     const FusionAppConfig& config)
    : config_(config),
      participant_(participant),
      fusion_(ekf_config, fusion_config(config)),
      health_(participant, "health"),
      estimates_(participant, "pose_estimate",
                 [this](const msg::PoseEstimate& s, const dds::fdds::SampleInfo&) { on_estimate(s); }),
      odometry_(participant, "odometry",
                [this](const msg::Odometry& s, const dds::fdds::SampleInfo&) { on_odometry(s); }) {
  // fused_state is transient local: a late-joining reader gets the writer's last sample.
  previous_.emplace(participant, "fused_state",
                    [this](const msg::FusedState& s, const dds::fdds::SampleInfo&) { on_previous(s); });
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

void FusionApp::on_previous(const msg::FusedState& previous) {
  if (previous.robot_id() != config_.robot_id) return;  // a teammate's state
  const Pose2 pose = dds::from_msg(previous.pose());
  const Eigen::Matrix3d covariance = from_msg(previous.covariance());
  const double t = dds::to_seconds(previous.stamp());
  if (!previous.localized()) return;  // a state never localized carries a meaningless pose
  std::lock_guard<std::mutex> lock(mutex_);
  // Placed at its stamp: the odometry fused since this process started is replayed from it. A
  // broken state (NaN, covariance not positive definite) is refused by the core.
  if (!resuming_ || fusion_.restore(t, pose, covariance) != FusionOutcome::Reset) return;
  last_solver_ = previous.last_solver();
  last_estimate_stamp_ = previous.last_estimate_stamp();
  last_frame_id_ = previous.last_frame_id();
  resumed_ = true;
}

msg::FusedState FusionApp::fused_state() const {
  msg::FusedState s;
  s.robot_id(config_.robot_id);
  s.stamp(dds::to_stamp(fusion_.time()));
  s.localized(fusion_.initialized());
  s.pose(dds::to_msg(fusion_.pose()));
  s.covariance(to_msg(fusion_.covariance()));
  s.last_solver(last_solver_);
  s.last_estimate_stamp(last_estimate_stamp_);
  s.last_frame_id(last_frame_id_);
  return s;
}

void FusionApp::on_odometry(const msg::Odometry& sample) {
  if (sample.robot_id() != config_.robot_id) return;  // a teammate's odometry
  ++received_;
  msg::FusedState state;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // NaN, implausible velocities, a stamp before the previous sample: dropped, not integrated.
    if (fusion_.add_odometry(dds::to_seconds(sample.stamp()), dds::from_msg(sample)) !=
        FusionOutcome::Predicted) {
      ++dropped_;
      return;
    }
    odometry_seen_ = true;
    if (resuming_) return;  // nothing is published in the resume window
    state = fused_state();
  }
  if (fused_->write(state)) ++published_;  // exists: resuming_ was false
}

void FusionApp::on_estimate(const msg::PoseEstimate& sample) {
  if (sample.robot_id() != config_.robot_id) return;  // a teammate's estimate
  ++received_;
  if (sample.status() != msg::POSE_OK) {  // the solver could not localize this frame
    ++ignored_;
    return;
  }
  const double t = dds::to_seconds(sample.stamp());
  std::lock_guard<std::mutex> lock(mutex_);
  switch (fusion_.add_estimate(t, dds::from_msg(sample.pose()), from_msg(sample.covariance()))) {
    case FusionOutcome::Applied:
    case FusionOutcome::Reset:
      ++applied_;
      last_solver_ = sample.solver();
      last_estimate_stamp_ = sample.stamp();
      last_frame_id_ = sample.frame_id();
      break;
    case FusionOutcome::Gated:  // implausible for the filter (Mahalanobis gate): not an error
      ++gated_;
      break;
    case FusionOutcome::TooOld:
      ++too_old_;
      ++dropped_;
      break;
    default:  // NaN pose, covariance not positive definite
      ++dropped_;
      break;
  }
}

void FusionApp::publish_health(msg::HealthState state, const std::string& detail) {
  const std::string text = detail + ": applied " + std::to_string(applied_) + ", gated " +
                           std::to_string(gated_) + ", not ok " + std::to_string(ignored_) + ", too old " +
                           std::to_string(too_old_);
  health_.write(dds::make_health(config_.process_name, config_.robot_id, state, text,
                                 {received_.load(), published_.load(), dropped_.load()}));
}

}  // namespace ilm
