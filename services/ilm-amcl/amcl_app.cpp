#include "amcl_app.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

#include "ilm/dds/control.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/health.hpp"

namespace ilm {

AmclApp::AmclApp(dds::Participant& participant, const FieldMap& map, const AmclConfig& amcl_config,
                 const AmclAppConfig& config)
    : config_(config),
      amcl_(map, amcl_config),
      ownership_(config.solver_name, config.strength),
      estimates_(participant, "pose_estimate",
                 [this](dds::fdds::DataWriterQos& qos) { ownership_.configure(qos); }),
      health_(participant, "health"),
      switcher_(ownership_, estimates_.get()),
      fused_(participant, "fused_state",
             [this](const msg::FusedState& s, const dds::fdds::SampleInfo&) { on_fused_state(s); }),
      odometry_reader_(participant, "odometry",
                       [this](const msg::Odometry& s, const dds::fdds::SampleInfo&) { on_odometry(s); }),
      landmarks_(participant, "landmarks",
                 [this](const msg::Landmarks& s, const dds::fdds::SampleInfo&) { on_landmarks(s); }),
      control_(participant, "control",
               [this](const msg::Control& s, const dds::fdds::SampleInfo&) { on_control(s); }),
      watch_(participant, config.robot_id, config.solver_name, [this] { on_primary_lost(); }) {
  observations_.reserve(64);
}

void AmclApp::on_fused_state(const msg::FusedState& sample) {
  if (sample.robot_id() != config_.robot_id) return;  // a teammate's state
  const std::optional<dds::FusedPrior> prior = dds::usable_prior(sample);
  std::lock_guard<std::mutex> lock(mutex_);
  prior_ = prior;
}

void AmclApp::on_odometry(const msg::Odometry& sample) {
  if (sample.robot_id() != config_.robot_id) return;  // a teammate's odometry
  const double t = dds::to_seconds(sample.stamp());
  const Odometry u = dds::from_msg(sample);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!std::isfinite(t) || !u.is_finite() || std::abs(u.v_forward) > kMaxSpeed ||
      std::abs(u.v_side) > kMaxSpeed || std::abs(u.yaw_rate) > kMaxYawRate || t < last_odometry_time_) {
    ++dropped_;
    return;
  }
  last_odometry_time_ = t;
  odometry_.emplace_back(t, u);
  integrate_odometry_until(t - kMaxOdometryWait);
}

void AmclApp::integrate_odometry_until(double t) {
  while (!odometry_.empty() && odometry_.front().first <= t) {
    amcl_.add_odometry(odometry_.front().first, odometry_.front().second);
    odometry_.pop_front();
  }
}

void AmclApp::maybe_start_from_prior(double t) {
  if (not_ok_in_a_row_ < kRestartAfterFrames || !prior_ || !prior_->current_at(t) || t < ignore_prior_until_)
    return;
  amcl_.initialize_around(prior_->pose);
  not_ok_in_a_row_ = 0;
}

void AmclApp::on_landmarks(const msg::Landmarks& sample) {
  if (sample.robot_id() != config_.robot_id) return;  // a teammate's frame
  ++received_;
  const double t = dds::to_seconds(sample.stamp());
  std::lock_guard<std::mutex> lock(mutex_);
  // The same frames as ilm-solver drops: an unknown enumerator, a non-finite stamp, off the timeline.
  if (!dds::from_msg(sample, observations_) || !std::isfinite(t) || timeline_.off(t)) {
    ++dropped_;
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  integrate_odometry_until(t);
  maybe_start_from_prior(t);
  const AmclEstimate& e = amcl_.add_frame(t, observations_);
  const double solve_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  if (e.status == AmclStatus::InvalidInput) {
    ++dropped_;
  } else {
    timeline_.take(t);
    last_frame_stamp_ = t;
  }
  const int seen = static_cast<int>(observations_.size());
  not_ok_in_a_row_ = e.status == AmclStatus::Ok && seen > 0 ? 0 : not_ok_in_a_row_ + 1;
  publish(dds::to_estimate(e, seen, config_.robot_id, sample.stamp(), sample.frame_id(), config_.solver_name,
                           solve_us, kMinSigma, kMinHeadingSigma));
}

void AmclApp::on_control(const msg::Control& sample) {
  if (sample.robot_id() != config_.robot_id || !dds::control_is_current(sample, dds::now_seconds())) return;
  std::lock_guard<std::mutex> lock(mutex_);
  switch (sample.command()) {
    case msg::CONTROL_SWAP_SOLVER:
      switcher_.request(sample.solver().to_string());  // set_qos, on the switcher's thread
      return;
    case msg::CONTROL_SET_POSE: {
      const Pose2 pose = dds::from_msg(sample.pose());
      if (!pose.is_finite()) return;
      amcl_.initialize_around(pose);
      spdlog::info("pose set to ({:.2f}, {:.2f}, {:.2f})", pose.x, pose.y, pose.theta);
      break;
    }
    case msg::CONTROL_RELOCALIZE:
      amcl_.initialize_uniform();  // the whole field: the robot may be anywhere
      spdlog::info("relocalizing");
      break;
  }
  // The fused state still holds the pose the operator does not trust: it restarts nothing for a while.
  not_ok_in_a_row_ = 0;
  ignore_prior_until_ = last_frame_stamp_ + kIgnorePriorAfterCommand;
}

void AmclApp::publish(const msg::PoseEstimate& estimate) {
  if (estimates_.write(estimate)) ++published_;
  last_estimate_.sent(estimate);
}

void AmclApp::on_primary_lost() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (const msg::PoseEstimate* estimate = last_estimate_.take_for_resend())
    if (estimates_.write(*estimate)) ++published_;
}

int AmclApp::strength() const {
  return ownership_.strength();
}

void AmclApp::publish_health(msg::HealthState state, const std::string& detail) {
  health_.write(dds::make_health(config_.process_name, config_.robot_id, state,
                                 detail + ", ownership strength " + std::to_string(strength()),
                                 {received_.load(), published_.load(), dropped_.load()}));
}

}  // namespace ilm
