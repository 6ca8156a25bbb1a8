#include "sim_app.hpp"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <thread>

#include "ilm/config/robot_config.hpp"
#include "ilm/dds/camera_convert.hpp"
#include "ilm/dds/convert.hpp"
#include "sim_resume.hpp"

namespace ilm {
namespace {

constexpr std::int64_t kNsPerSecond = 1000000000;
/// A tick later than this behind its schedule makes `health` report HEALTH_DEGRADED.
constexpr std::int64_t kLagWarningNs = 100000000;

std::int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double seconds_of(std::int64_t ns) {
  return static_cast<double>(ns) * 1e-9;
}

/// Sleeps this much short of a tick and spins the rest: a sleeping thread wakes a fraction of a
/// millisecond late, and every sample is stamped with its tick, so a late wake-up would be counted
/// as latency of everything downstream of the simulator. The spin is short enough to cost little
/// of a core at the default rates.
constexpr auto kSpinBeforeTick = std::chrono::microseconds(300);

/// Waits until `deadline` or a shutdown signal (true): sleeps on the signal to kSpinBeforeTick
/// before it, then spins (checking the signal once more at the end).
bool wait_until(dds::ShutdownSignal& shutdown, std::chrono::steady_clock::time_point deadline) {
  using namespace std::chrono;
  const auto sleep_end = deadline - kSpinBeforeTick;
  for (;;) {
    const auto remaining = sleep_end - steady_clock::now();
    if (remaining <= steady_clock::duration::zero()) break;
    const auto whole_ms = duration_cast<milliseconds>(remaining);
    if (whole_ms.count() == 0) {
      std::this_thread::sleep_until(sleep_end);
      break;
    }
    if (shutdown.wait_for(whole_ms)) return true;
  }
  while (steady_clock::now() < deadline) {
  }
  return shutdown.wait_for(milliseconds(0));
}

}  // namespace

SimApp::SimApp(dds::Participant& participant, const FieldMap& map, const SimConfig& config,
               std::string process_name, bool camera_pose_whole)
    : config_(config),
      process_name_(std::move(process_name)),
      robot_(map, config),
      whole_pose_kinematics_(
          config.camera_mode && camera_pose_whole
              ? std::optional<camera::RobotKinematics>(load_robot_config(config.robot).kinematics)
              : std::nullopt),
      detections_(participant, "detections"),
      camera_detections_(participant, "camera_detections"),
      odometry_(participant, "odometry"),
      ground_truth_(participant, "sim/ground_truth"),
      health_(participant, process_name_, config.robot_id) {}

void SimApp::send_game_packets(const std::string& target) {
  if (robot_.game_script().events.empty())
    throw std::invalid_argument(
        "--gamecontroller needs a game script (--game-script or the config's game_script)");
  game_packets_ = std::make_unique<GamePacketSender>(target, robot_.game_script());
  spdlog::info("sending GameController packets (version {}) to {} at {} Hz", robot_.game_script().version,
               target, robot_.game_script().packet_rate);
}

msg::TimeStamp SimApp::stamp_of(std::int64_t t_ns) const {
  return dds::stamp_from_ns(start_ns_ + clock_offset_ns_ + t_ns);
}

bool SimApp::take_faults(std::int64_t t_ns) {
  if (!faults_) return true;
  const auto step_ns = std::llround(faults_->clock_step * 1e9);
  for (; faults_->steps_forward > 0; --faults_->steps_forward) clock_offset_ns_ += step_ns;
  for (; faults_->steps_back > 0; --faults_->steps_back) clock_offset_ns_ -= step_ns;
  for (; faults_->gap_requests > 0; --faults_->gap_requests)
    odometry_gap_end_ns_ = t_ns + std::llround(faults_->odometry_gap * 1e9);
  for (; faults_->burst_requests > 0; --faults_->burst_requests) {
    // Late and duplicated: the last samples once more, as a link that delivers twice would.
    for (const msg::Detections& d : recent_frames_) count(detections_.write(d));
    for (const msg::CameraDetections& d : recent_camera_frames_) count(camera_detections_.write(d));
    for (const msg::Odometry& o : recent_odometry_) count(odometry_.write(o));
    spdlog::warn("fault: wrote the last {} odometry samples and {} frames again", recent_odometry_.size(),
                 recent_frames_.size() + recent_camera_frames_.size());
  }
  return t_ns >= odometry_gap_end_ns_;
}

void SimApp::count(bool written) {
  // A simulator takes nothing in; `dropped` counts the samples its writers refused.
  health_.count_write(written);
}

msg::Odometry SimApp::make_odometry(std::int64_t t_ns, const Odometry& u) const {
  return dds::to_msg(u, config_.robot_id, stamp_of(t_ns));
}

msg::GroundTruth SimApp::make_truth(std::int64_t t_ns, const sim::TrajectorySample& truth) const {
  msg::GroundTruth g;
  g.robot_id(config_.robot_id);
  g.stamp(stamp_of(t_ns));
  g.pose(dds::to_msg(truth.pose));
  return g;
}

msg::Detections SimApp::make_frame(std::int64_t t_ns, const std::vector<sim::SimDetection>& frame) const {
  msg::Detections d;
  d.robot_id(config_.robot_id);
  d.stamp(stamp_of(t_ns));  // the exposure time
  d.frame_id(frames_ + 1);  // counted when written
  d.items().reserve(std::min(frame.size(), dds::kMaxLandmarkItems));
  for (const sim::SimDetection& s : frame) {
    if (d.items().size() == dds::kMaxLandmarkItems) break;
    d.items().push_back(dds::to_msg(s.observation));
  }
  return d;
}

msg::CameraDetections SimApp::make_camera_frame(std::int64_t t_ns, const sim::CameraSimFrame& frame) const {
  camera::CameraFrame reported = frame.reported;
  if (whole_pose_kinematics_)
    reported.camera_pose = camera::camera_pose_of(*whole_pose_kinematics_, reported.head, reported.torso);
  // Stamped with the exposure time; frame_id counted when written.
  return dds::to_msg(reported, config_.robot_id, stamp_of(t_ns), frames_ + 1, "head");
}

void SimApp::publish_health(msg::HealthState state, const std::string& detail) {
  health_.publish(state, detail);
}

std::int64_t SimApp::start_or_resume() {
  const std::int64_t now = wall_now_ns();
  start_ns_ = now;
  if (resume_path_.empty()) return 0;
  std::string why;
  const std::optional<SimResumePoint> point =
      load_resume_point(resume_path_, config_, resume_max_age_, seconds_of(now), why);
  if (!why.empty()) spdlog::warn("{}: the run starts afresh", why);
  if (!point) return 0;
  start_ns_ = point->start_ns;
  const std::int64_t resume_at = now - start_ns_;
  while (!robot_.finished() && robot_.next_ns() < resume_at) {
    const sim::SimulatedInstant skipped = robot_.next();
    if (skipped.frame || skipped.camera_frame) ++frames_;  // frame ids go on where they were
  }
  if (game_packets_) game_packets_->skip_to(resume_at);
  spdlog::warn("resumed the run at t={:.3f} s from {}: the robot walked on meanwhile", seconds_of(resume_at),
               resume_path_);
  return resume_at;
}

void SimApp::write_resume_point(std::int64_t now_wall_ns) {
  if (resume_path_.empty()) return;
  std::string error;
  const SimResumePoint point{config_.robot_id, config_.shape, config_.seed, start_ns_,
                             seconds_of(now_wall_ns)};
  if (!ilm::write_resume_point(resume_path_, point, error) && !warned_resume_unwritable_) {
    spdlog::warn("{} (a restarted ilm-sim will start its run afresh)", error);
    warned_resume_unwritable_ = true;
  }
}

void SimApp::run(dds::ShutdownSignal& shutdown) {
  const std::int64_t resume_at = start_or_resume();
  // The steady clock's instant of simulation time 0 (in the past when resumed).
  const Clock::time_point start = Clock::now() - std::chrono::nanoseconds(resume_at);
  std::int64_t health_k = (resume_at + kNsPerSecond - 1) / kNsPerSecond, max_lag_ns = 0;
  bool finished = true;  // false when a signal ends the run: the world goes on without it
  for (;;) {
    const std::int64_t t_health = health_k * kNsPerSecond;
    const std::int64_t t_packet =
        game_packets_ ? game_packets_->next_ns() : std::numeric_limits<std::int64_t>::max();
    const std::int64_t t_ns = std::min({robot_.next_ns(), t_health, t_packet});
    if (t_ns >= robot_.stop_ns()) break;
    const Clock::time_point deadline = start + std::chrono::nanoseconds(t_ns);
    // The samples of this instant are drawn before it comes, so that they leave at their stamp
    // (the random draws keep their order: the output depends on the seed only).
    std::optional<msg::GroundTruth> true_pose;
    std::optional<msg::Detections> frame;
    std::optional<msg::CameraDetections> camera_frame;
    std::optional<msg::Odometry> odometry;
    if (robot_.next_ns() == t_ns) {
      const sim::SimulatedInstant due = robot_.next();
      if (due.frame) frame = make_frame(t_ns, *due.frame);
      if (due.camera_frame) camera_frame = make_camera_frame(t_ns, *due.camera_frame);
      if (due.odometry) {
        true_pose = make_truth(t_ns, due.truth);
        odometry = make_odometry(t_ns, *due.odometry);
      }
    }
    if (wait_until(shutdown, deadline)) {
      finished = false;
      break;
    }
    max_lag_ns = std::max<std::int64_t>(
        max_lag_ns, std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - deadline).count());
    // At a shared instant the frame goes first: its way through perception, solver and fusion is
    // the latency the monitor measures, and a write to a sleeping reader is not free
    // (the reliable ground truth's the dearest). The ground truth follows at once, long before the
    // frame's landmarks reach the monitor (which records the frame with the truth at its stamp);
    // the odometry goes last, so that fusion gets busy with it after perception has the frame.
    const bool odometry_flows = take_faults(t_ns);
    if (frame) {
      count(detections_.write(*frame));
      ++frames_;
      if (faults_) {
        recent_frames_.push_back(*frame);
        if (recent_frames_.size() > static_cast<std::size_t>(faults_->burst / 5)) recent_frames_.pop_front();
      }
    }
    if (camera_frame) {
      count(camera_detections_.write(*camera_frame));
      ++frames_;
      if (faults_) {
        recent_camera_frames_.push_back(*camera_frame);
        if (recent_camera_frames_.size() > static_cast<std::size_t>(faults_->burst / 5))
          recent_camera_frames_.pop_front();
      }
    }
    if (true_pose) count(ground_truth_.write(*true_pose));
    if (odometry) {
      if (odometry_flows) count(odometry_.write(*odometry));  // else a stalled state estimator
      if (faults_ && odometry_flows) {
        recent_odometry_.push_back(*odometry);
        if (recent_odometry_.size() > static_cast<std::size_t>(faults_->burst)) recent_odometry_.pop_front();
      }
    }
    if (t_ns == t_packet) game_packets_->send_next();
    if (t_ns == t_health) {
      const std::string where =
          fmt::format("t={:.0f} s, {} frames, shape {}", seconds_of(t_ns), frames_, config_.shape);
      if (game_packets_ && game_packets_->failed() > 0)
        publish_health(msg::HEALTH_DEGRADED,
                       fmt::format("{} of {} GameController packets refused; {}", game_packets_->failed(),
                                   game_packets_->failed() + game_packets_->sent(), where));
      else if (max_lag_ns > kLagWarningNs)
        publish_health(msg::HEALTH_DEGRADED,
                       fmt::format("behind real time by {} ms; {}", max_lag_ns / 1000000, where));
      else
        publish_health(msg::HEALTH_OK, "running: " + where);
      max_lag_ns = 0;
      ++health_k;
      write_resume_point(wall_now_ns());
    }
  }
  // A finished run leaves no resume point: the next instance starts a run of its own.
  if (finished && !resume_path_.empty()) std::remove(resume_path_.c_str());
  publish_health(msg::HEALTH_STOPPING, "stopping after " + std::to_string(frames_) + " frames");
  spdlog::info("stopping after {} frames, {} samples published", frames_, health_.published());
}

}  // namespace ilm
