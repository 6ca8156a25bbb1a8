#pragma once
// ilm-sim's DDS side: a robot walking a trajectory in real time, its camera and its state
// estimator. Publishes `detections` (at the frame rate), `odometry` and `sim/ground_truth` (at the
// odometry rate) and `health` (every second). The simulated camera sits at the body origin facing
// forward, so its detections are in the body frame: the perception adapter's identity camera pose.
// In camera mode (SimConfig::camera_mode, docs/camera.md) it publishes `camera_detections`
// instead: the pixels a camera on the robot's scanning head sees, its model, and the head and
// torso angles as the robot measures them (or, with camera_pose_whole, the camera pose made of
// them).
//
// What it publishes is sim::SimulatedRobot's (ilm/sim/simulated_robot.hpp), which
// ilm-make-sample-log writes offline: the same settings and seed give the same samples in both.
// Time: simulation time 0 is the wall-clock time of run(); every sample is stamped with
// start + t. Ticks follow the robot's schedule on the steady clock (t_k = k / rate, in whole
// nanoseconds), so the rates hold without drift, and a late tick is caught up, never skipped:
// what is published depends on the settings and the seed only, not on the timing.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include "game_packet_sender.hpp"
#include "ilm/config/sim_config.hpp"
#include "ilm/core/model/field_map.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/health_reporter.hpp"
#include "ilm/dds/shutdown.hpp"
#include "ilm/sim/simulated_robot.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm {

/// Faults on request, for tools/fault_matrix.sh (docs/robustness.md); off unless --fault-signals
/// installs the handlers (main.cpp), which only raise these flags. The run loop takes each one at
/// its next tick.
struct SimFaults {
  double odometry_gap = 2.0;  ///< [s] SIGUSR1: publish no odometry for this long (frames go on)
  double clock_step = 5.0;    ///< [s] SIGRTMIN: every stamp this much later; SIGRTMIN+1: earlier
  int burst = 50;             ///< SIGUSR2: write the last this many odometry samples (and frames) again
  std::atomic<int> gap_requests{0}, burst_requests{0}, steps_forward{0}, steps_back{0};
};

class SimApp {
 public:
  /// `config` must have passed validate_sim_config. Throws for an unknown shape.
  /// `camera_pose_whole`: in camera mode, publish each frame's camera pose (made of the measured
  /// head and torso angles through the robot file's chain) instead of the angles.
  SimApp(dds::Participant& participant, const FieldMap& map, const SimConfig& config,
         std::string process_name = "ilm-sim", bool camera_pose_whole = false);

  /// Fault hooks to obey (nullptr: none); must outlive run().
  void set_faults(SimFaults* faults) { faults_ = faults; }
  /// Sends the game script's GameController packets to `target` (ADDRESS:PORT) while it runs.
  /// Throws std::invalid_argument without a game script or for a bad target.
  void send_game_packets(const std::string& target);
  /// Keeps a resume point in `path` (sim_resume.hpp; empty: none) and resumes from one at most
  /// `max_age` [s] old.
  void set_resume_file(std::string path, double max_age) {
    resume_path_ = std::move(path);
    resume_max_age_ = max_age;
  }
  /// Runs the simulation from now (or from the resume point's simulation time of now) until its
  /// laps or duration end, or until SIGINT/SIGTERM. Publishes a last `health` sample with
  /// HEALTH_STOPPING.
  void run(dds::ShutdownSignal& shutdown);

  /// [s] simulation time at which run() stops by itself; infinity when it runs until a signal.
  double stop_time() const { return robot_.stop_time(); }
  const sim::Trajectory& trajectory() const { return robot_.trajectory(); }

  unsigned long long frames_published() const { return frames_; }
  unsigned long long samples_published() const { return health_.published(); }

 private:
  using Clock = std::chrono::steady_clock;

  msg::Odometry make_odometry(std::int64_t t_ns, const Odometry& noisy) const;
  msg::GroundTruth make_truth(std::int64_t t_ns, const sim::TrajectorySample& truth) const;
  msg::Detections make_frame(std::int64_t t_ns, const std::vector<sim::SimDetection>& frame) const;
  msg::CameraDetections make_camera_frame(std::int64_t t_ns, const sim::CameraSimFrame& frame) const;
  void publish_health(msg::HealthState state, const std::string& detail);
  msg::TimeStamp stamp_of(std::int64_t t_ns) const;
  void count(bool written);
  /// Takes the fault requests raised since the last tick; false while odometry is to be withheld.
  bool take_faults(std::int64_t t_ns);
  /// Sets start_ns_ (now, or the resume point's) and returns the simulation time [ns] to go on
  /// from: the robot and the packets are moved on to it, drawing what they skip (same seed, same
  /// samples after it).
  std::int64_t start_or_resume();
  void write_resume_point(std::int64_t now_wall_ns);

  SimConfig config_;
  std::string process_name_;
  sim::SimulatedRobot robot_;
  std::int64_t start_ns_ = 0;  // [ns since the epoch] simulation time 0
  // Faults (SimFaults): the stamps' offset, the end of an odometry gap [ns simulation time], and
  // the last samples written, for a burst of late duplicates.
  SimFaults* faults_ = nullptr;
  std::int64_t clock_offset_ns_ = 0, odometry_gap_end_ns_ = 0;
  std::deque<msg::Odometry> recent_odometry_;
  std::deque<msg::Detections> recent_frames_;
  std::deque<msg::CameraDetections> recent_camera_frames_;
  unsigned long long frames_ = 0;
  std::string resume_path_;
  double resume_max_age_ = 10.0;
  bool warned_resume_unwritable_ = false;
  std::unique_ptr<GamePacketSender> game_packets_;  ///< --gamecontroller; null without
  /// Camera mode with camera_pose_whole: the chain that turns the measured angles into a pose.
  std::optional<camera::RobotKinematics> whole_pose_kinematics_;
  dds::Writer<msg::Detections, msg::DetectionsPubSubType> detections_;
  dds::Writer<msg::CameraDetections, msg::CameraDetectionsPubSubType> camera_detections_;
  dds::Writer<msg::Odometry, msg::OdometryPubSubType> odometry_;
  dds::Writer<msg::GroundTruth, msg::GroundTruthPubSubType> ground_truth_;
  dds::HealthReporter health_;
};

}  // namespace ilm
