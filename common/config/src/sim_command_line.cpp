#include "ilm/config/sim_command_line.hpp"

namespace ilm {
namespace {

std::string shape_list() {
  std::string out;
  for (const std::string& shape : sim_trajectory_shapes()) out += (out.empty() ? "" : ", ") + shape;
  return out;
}

}  // namespace

/// --name bound to given_.*member; copied over the file's value when given.
template <class T>
CLI::Option* SimCommandLine::add_setting(CLI::App& cli, const std::string& name, T SimConfig::*member,
                                         const std::string& help) {
  CLI::Option* option = cli.add_option(name, given_.*member, help)->capture_default_str();
  overrides_.push_back([this, option, member](SimConfig& config) {
    if (option->count() > 0) config.*member = given_.*member;
  });
  return option;
}

void SimCommandLine::add_to(CLI::App& cli) {
  cli.add_option("--config", config_path_, "sim YAML (config/services/sim.yaml); default built-in");
  add_setting(cli, "--robot-id", &SimConfig::robot_id, "robot id of every sample")->envname("ILM_ROBOT_ID");
  add_setting(cli, "--field", &SimConfig::field, "field YAML; default RoboCup AdultSize");
  add_setting(cli, "--shape", &SimConfig::shape, shape_list())->check(CLI::IsMember(sim_trajectory_shapes()));
  add_setting(cli, "--speed", &SimConfig::speed, "walking speed [m/s]")->check(CLI::PositiveNumber);
  add_setting(cli, "--turn-rate", &SimConfig::turn_rate, "turning rate in place [rad/s]")
      ->check(CLI::PositiveNumber);
  add_setting(cli, "--standing-time", &SimConfig::standing_time, "standing on the touch line first [s]")
      ->check(CLI::NonNegativeNumber);
  add_setting(cli, "--start-x-fraction", &SimConfig::start_x_fraction,
              "start on the touch line at x = -F * field_length / 2")
      ->check(CLI::Range(0.0, 1.0));
  CLI::Option* laps =
      add_setting(cli, "--laps", &SimConfig::laps, "stop after N laps (after the walk in; 0: no limit)")
          ->check(CLI::NonNegativeNumber);
  CLI::Option* duration = add_setting(cli, "--duration", &SimConfig::duration,
                                      "stop after S seconds (0: run until SIGINT/SIGTERM)")
                              ->check(CLI::NonNegativeNumber);
  laps->excludes(duration);
  // Either one replaces both of the file's stop keys: the command line says when to stop.
  overrides_.push_back([laps, duration](SimConfig& config) {
    if (laps->count() > 0) config.duration = 0.0;
    if (duration->count() > 0) config.laps = 0.0;
  });
  add_setting(cli, "--frame-rate", &SimConfig::frame_rate, "detection frames per second")
      ->check(CLI::Range(1e-3, 1000.0));
  add_setting(cli, "--odometry-rate", &SimConfig::odometry_rate,
              "odometry and ground-truth samples per second")
      ->check(CLI::Range(1e-3, 1000.0));
  add_setting(cli, "--odometry-noise", &SimConfig::odometry_noise,
              "uniform +- per 10 ms on odometry [m, rad]")
      ->check(CLI::NonNegativeNumber);
  add_setting(cli, "--seed", &SimConfig::seed, "random seed (the same seed gives the same samples)");
  add_setting(cli, "--noise", &SimConfig::noise, "uniform +- noise on detections [m]")
      ->check(CLI::NonNegativeNumber);
  add_setting(cli, "--misclassification", &SimConfig::misclassification, "probability of a wrong type")
      ->check(CLI::Range(0.0, 1.0));
  add_setting(cli, "--false-positives", &SimConfig::false_positives, "expected false detections per frame")
      ->check(CLI::Range(0.0, 64.0));
  add_setting(cli, "--miss-rate", &SimConfig::miss_rate, "probability a visible landmark is missed")
      ->check(CLI::Range(0.0, 1.0));
  add_setting(cli, "--range", &SimConfig::range, "camera range [m]")->check(CLI::PositiveNumber);
  add_setting(cli, "--min-range", &SimConfig::min_range, "nearest detected landmark [m]")
      ->check(CLI::NonNegativeNumber);
  add_setting(cli, "--fov", &SimConfig::fov, "camera field of view [deg]")->check(CLI::Range(1e-3, 360.0));
  // Camera mode (docs/camera.md).
  CLI::Option* camera = cli.add_flag("--camera,--camera-mode", given_.camera_mode,
                                     "camera mode: pixels through the robot file's camera model");
  overrides_.push_back([camera](SimConfig& config) {
    if (camera->count() > 0) config.camera_mode = true;
  });
  add_setting(cli, "--robot", &SimConfig::robot, "robot file for camera mode (config/robot/*.yaml)");
  add_setting(cli, "--game-script", &SimConfig::game_script,
              "game script (config/sim/games/*.yaml): the game's states, penalties, placements, kidnaps");
  add_setting(cli, "--head-yaw-amplitude", &SimConfig::head_yaw_amplitude, "head yaw sweep +- [deg]")
      ->check(CLI::Range(0.0, 120.0));
  add_setting(cli, "--head-scan-frequency", &SimConfig::head_scan_frequency, "head sweeps per second [Hz]")
      ->check(CLI::Range(0.0, 5.0));
  add_setting(cli, "--gait-frequency", &SimConfig::gait_frequency, "steps per second while walking [Hz]")
      ->check(CLI::Range(0.0, 10.0));
  add_setting(cli, "--sway-roll", &SimConfig::sway_roll, "torso roll amplitude while walking [deg]")
      ->check(CLI::Range(0.0, 20.0));
  add_setting(cli, "--sway-pitch", &SimConfig::sway_pitch, "torso pitch amplitude while walking [deg]")
      ->check(CLI::Range(0.0, 20.0));
  add_setting(cli, "--tilt-error-time", &SimConfig::tilt_error_time,
              "correlation time of the IMU tilt error [s]")
      ->check(CLI::PositiveNumber);
}

SimConfig SimCommandLine::resolve() const {
  SimConfig config = config_path_.empty() ? SimConfig{} : load_sim_config(config_path_);
  for (const auto& apply : overrides_) apply(config);
  validate_sim_config(config,
                      config_path_.empty() ? "command line" : config_path_ + " with the command line");
  return config;
}

}  // namespace ilm
