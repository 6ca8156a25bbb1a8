#pragma once
// The simulated robot of a SimConfig (config/services/sim.yaml), sample by sample: its true pose
// along the trajectory, its camera's frames and its state estimator's odometry, each on its own
// schedule and from its own random stream. The one producer behind both ilm-sim (live, over DDS,
// in real time) and ilm-make-sample-log (offline, into a log file): the same configuration and
// seed give the same detections and odometry in both.
//
// Schedule: tick k of a stream at rate r is at t_k = k / r, in whole nanoseconds (computed from
// the index, so it never drifts); a frame and an odometry sample due at the same instant come
// together. Randomness: the detections draw from mt19937(seed), the odometry from its own
// generator seeded with (seed, 0x0d0), so the odometry noise does not depend on how many
// detections were drawn, and the other way round. In camera mode (SimConfig::camera_mode) the
// frames are pixels of a CameraView (camera_view.hpp), whose sensor errors draw from a third
// generator seeded with (seed, 0xca3). With a game script (SimConfig::game_script) the true
// motion is the trajectory as the game interrupts it (ScriptedMotion: penalties, placements,
// kidnaps).

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "ilm/config/sim_config.hpp"
#include "ilm/core/model/field_map.hpp"
#include "ilm/sim/camera.hpp"
#include "ilm/sim/camera_view.hpp"
#include "ilm/sim/odometry.hpp"
#include "ilm/sim/scripted_motion.hpp"
#include "ilm/sim/trajectory.hpp"

namespace ilm::sim {

/// The sim models of a validated SimConfig.
TrajectoryConfig trajectory_config_of(const SimConfig& config);
CameraModel camera_of(const SimConfig& config);
DetectionNoise detection_noise_of(const SimConfig& config);
OdometryNoise odometry_noise_of(const SimConfig& config);
/// The camera mode's view of a SimConfig with camera_mode (reads its robot file; throws
/// ConfigError for a bad one).
CameraViewConfig camera_view_of(const SimConfig& config);

/// [ns] time of tick `k` of a stream at `rate_hz`.
std::int64_t tick_ns(std::int64_t k, double rate_hz);

/// What is due at one instant of the schedule.
struct SimulatedInstant {
  std::int64_t t_ns = 0;                           ///< [ns] simulation time
  TrajectorySample truth;                          ///< the true pose and velocity at t
  std::optional<std::vector<SimDetection>> frame;  ///< a frame of body-frame detections, when one is due
  std::optional<CameraSimFrame> camera_frame;      ///< camera mode: a frame of pixels instead
  std::optional<Odometry> odometry;                ///< an odometry (and ground-truth) sample, when due
};

class SimulatedRobot {
 public:
  /// `config` must have passed validate_sim_config. Throws std::invalid_argument for an unknown
  /// shape, ConfigError for a bad game script.
  SimulatedRobot(const FieldMap& map, const SimConfig& config);

  /// [ns] simulation time of the next due sample.
  std::int64_t next_ns() const;
  /// [s] simulation time at which the run ends (config laps or duration); infinity without either.
  double stop_time() const { return stop_time_; }
  /// [ns] stop_time(); the largest int64 without an end.
  std::int64_t stop_ns() const { return stop_ns_; }
  /// True when the next sample is at or past the end.
  bool finished() const { return next_ns() >= stop_ns_; }

  /// Draws what is due at next_ns() and moves on.
  SimulatedInstant next();

  const Trajectory& trajectory() const { return motion_.trajectory(); }
  const SimConfig& config() const { return config_; }
  /// The game script of the config (empty events without one).
  const GameScript& game_script() const { return game_script_; }

 private:
  FieldMap map_;
  SimConfig config_;
  GameScript game_script_;
  ScriptedMotion motion_;
  CameraModel camera_;
  DetectionNoise detection_noise_;
  OdometryNoise odometry_noise_;
  std::optional<CameraView> camera_view_;  ///< camera mode only
  std::mt19937 detection_rng_, odometry_rng_;
  double stop_time_;
  std::int64_t stop_ns_;
  std::int64_t frame_k_ = 0, odometry_k_ = 0;
};

}  // namespace ilm::sim
