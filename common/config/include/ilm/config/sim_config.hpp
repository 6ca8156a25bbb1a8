#pragma once
// The field simulator's settings (config/services/sim.yaml, read by ilm-sim --config): trajectory,
// camera, detection and odometry noise, rates, seed. ilm-sim and ilm-make-sample-log both take it
// (with the same options, sim_command_line.hpp), and both draw from the robot sim::SimulatedRobot
// makes of it (ilm/sim/simulated_robot.hpp). Plain fields only: ilm_config does not link ilm_sim.
//
// Keys (all optional, absent = the default below; the YAML key is the member name):
//   robot_id, field, shape, speed, turn_rate, standing_time, start_x_fraction, laps, duration, frame_rate,
//   odometry_rate, odometry_noise, seed, noise, misclassification, false_positives, miss_rate,
//   range, min_range, fov, camera_mode, robot, head_yaw_amplitude, head_scan_frequency,
//   gait_frequency, sway_roll, sway_pitch, tilt_error_time, game_script
// An unknown key, a value of the wrong type or out of range throws ilm::ConfigError naming the
// file, the key and the reason.

#include <cstdint>
#include <string>
#include <vector>

#include "ilm/config/config_error.hpp"

namespace ilm {

struct SimConfig {
  std::string robot_id = "robot1";  ///< key of every published sample (at most 32 characters)
  /// Field YAML (config/field/); empty = the built-in RoboCup AdultSize field. A relative path in
  /// a sim file is taken relative to that file's directory.
  std::string field;

  // Trajectory (sim::TrajectoryConfig; the robot enters from its own touch line).
  std::string shape = "rectangle";  ///< one of sim_trajectory_shapes()
  double speed = 0.5;               ///< [m/s] walking speed, > 0
  double turn_rate = 1.0;           ///< [rad/s] turning in place, > 0
  double standing_time = 2.0;       ///< [s] standing on the touch line before walking in, >= 0
  /// Start on the touch line at x = -start_x_fraction * field_length / 2, in [0, 1].
  double start_x_fraction = 0.5;

  // When to stop: the earlier of the two limits that are set (0 = no limit; both 0 = run until
  // SIGINT/SIGTERM). `laps` counts laps after the walk in from the touch line.
  double laps = 0.0;      ///< >= 0
  double duration = 0.0;  ///< [s] simulation time, >= 0

  double frame_rate = 20.0;      ///< [Hz] detection frames, in (0, 1000]
  double odometry_rate = 100.0;  ///< [Hz] odometry and ground truth, in (0, 1000]
  /// [m, rad] uniform +-this added per 10 ms to position and heading (the paper's 0.02), >= 0.
  double odometry_noise = 0.02;
  std::uint32_t seed = 1;  ///< one seed for detections, odometry and the random walk

  // Detections (sim::DetectionNoise).
  double noise = 0.5;              ///< [m] uniform +-this on each body-frame coordinate, >= 0
  double misclassification = 0.0;  ///< probability of a wrong landmark type, in [0, 1]
  double false_positives = 0.0;    ///< expected spurious detections per frame, in [0, 64]
  double miss_rate = 0.0;          ///< probability a visible landmark is not reported, in [0, 1]

  // Camera (sim::CameraModel).
  double range = 7.0;      ///< [m] farther landmarks are not seen, > min_range
  double min_range = 0.3;  ///< [m] closer ones are below the image, >= 0
  double fov = 110.0;      ///< [deg] horizontal field of view, in (0, 360]

  // Camera mode (docs/camera.md): frames of pixels from a camera on a scanning head on a swaying
  // torso, through the robot file's camera model, instead of the paper's body-frame noise (noise,
  // min_range and fov are then unused: the image and its distortion decide what is seen).
  bool camera_mode = false;
  /// Robot file (config/robot/*.yaml), relative to the sim file's directory unless absolute;
  /// required in camera mode.
  std::string robot;
  double head_yaw_amplitude = 60.0;   ///< [deg] the head sweeps yaw in +-this, in [0, 120]
  double head_scan_frequency = 0.25;  ///< [Hz] sweeps per second, in [0, 5]
  double gait_frequency = 1.8;        ///< [Hz] steps per second while walking, in [0, 10]
  double sway_roll = 2.0;  ///< [deg] torso roll amplitude while walking (one cycle per two steps), in [0, 20]
  double sway_pitch = 1.0;  ///< [deg] torso pitch amplitude while walking (one cycle per step), in [0, 20]
  /// [s] correlation time of the IMU's tilt error (a Gauss-Markov process of the robot file's
  /// sigma), > 0.
  double tilt_error_time = 2.0;

  /// Game script (ilm/config/game_script.hpp, config/sim/games/), relative to the sim file's
  /// directory unless absolute; empty: no game, the robot walks its trajectory undisturbed.
  std::string game_script;
};

/// The trajectory names `shape` accepts: rectangle, c, x, zigzag, random_walk.
const std::vector<std::string>& sim_trajectory_shapes();

/// Throws ConfigError(origin, key, reason) for the first setting out of range (`origin` is the
/// file name, or e.g. "command line" for settings that came from there).
void validate_sim_config(const SimConfig& config, const std::string& origin);

/// Reads and validates a sim file. An empty file gives the defaults.
SimConfig load_sim_config(const std::string& path);

}  // namespace ilm
