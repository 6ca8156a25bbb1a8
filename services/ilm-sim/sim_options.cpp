#include "sim_options.hpp"

namespace ilm {
namespace {

/// --name bound to options.given.*member; copied over the file's value when given.
template <class T>
CLI::Option* add_setting(CLI::App& cli, SimOptions& options, const std::string& name, T SimConfig::*member,
                         const std::string& help) {
  CLI::Option* option = cli.add_option(name, options.given.*member, help)->capture_default_str();
  options.overrides.push_back([option, member, &options](SimConfig& config) {
    if (option->count() > 0) config.*member = options.given.*member;
  });
  return option;
}

std::string shape_list() {
  std::string out;
  for (const std::string& shape : sim_trajectory_shapes()) out += (out.empty() ? "" : ", ") + shape;
  return out;
}

}  // namespace

void add_sim_options(CLI::App& cli, SimOptions& o) {
  cli.add_option("--config", o.config_path, "sim YAML (config/services/sim.yaml); default built-in");

  // --robot-id and --duration are keys of the sim's config (its file may set them), not the
  // shared options of ilm/dds/service.hpp; their names, help and variables are the same.
  add_setting(cli, o, "--robot-id", &SimConfig::robot_id, "robot id of every sample")
      ->envname("ILM_ROBOT_ID");
  add_setting(cli, o, "--field", &SimConfig::field, "field YAML; default RoboCup AdultSize");
  add_setting(cli, o, "--shape", &SimConfig::shape, shape_list())
      ->check(CLI::IsMember(sim_trajectory_shapes()));
  add_setting(cli, o, "--speed", &SimConfig::speed, "walking speed [m/s]")->check(CLI::PositiveNumber);
  add_setting(cli, o, "--turn-rate", &SimConfig::turn_rate, "turning rate in place [rad/s]")
      ->check(CLI::PositiveNumber);
  add_setting(cli, o, "--standing-time", &SimConfig::standing_time, "standing on the touch line first [s]")
      ->check(CLI::NonNegativeNumber);
  add_setting(cli, o, "--start-x-fraction", &SimConfig::start_x_fraction,
              "start on the touch line at x = -F * field_length / 2")
      ->check(CLI::Range(0.0, 1.0));
  CLI::Option* laps =
      add_setting(cli, o, "--laps", &SimConfig::laps, "stop after N laps (after the walk in; 0: no limit)")
          ->check(CLI::NonNegativeNumber);
  CLI::Option* duration = add_setting(cli, o, "--duration", &SimConfig::duration,
                                      "stop after S seconds (0: run until SIGINT/SIGTERM)")
                              ->check(CLI::NonNegativeNumber);
  laps->excludes(duration);
  // Either one replaces both of the file's stop keys: the command line says when to stop.
  o.overrides.push_back([laps, duration](SimConfig& config) {
    if (laps->count() > 0) config.duration = 0.0;
    if (duration->count() > 0) config.laps = 0.0;
  });
  add_setting(cli, o, "--frame-rate", &SimConfig::frame_rate, "detection frames per second")
      ->check(CLI::Range(1e-3, 1000.0));
  add_setting(cli, o, "--odometry-rate", &SimConfig::odometry_rate,
              "odometry and ground-truth samples per second")
      ->check(CLI::Range(1e-3, 1000.0));
  add_setting(cli, o, "--odometry-noise", &SimConfig::odometry_noise,
              "uniform +- per 10 ms on odometry [m, rad]")
      ->check(CLI::NonNegativeNumber);
  add_setting(cli, o, "--seed", &SimConfig::seed, "random seed (the same seed gives the same samples)");
  add_setting(cli, o, "--noise", &SimConfig::noise, "uniform +- noise on detections [m]")
      ->check(CLI::NonNegativeNumber);
  add_setting(cli, o, "--misclassification", &SimConfig::misclassification, "probability of a wrong type")
      ->check(CLI::Range(0.0, 1.0));
  add_setting(cli, o, "--false-positives", &SimConfig::false_positives, "expected false detections per frame")
      ->check(CLI::Range(0.0, 64.0));
  add_setting(cli, o, "--miss-rate", &SimConfig::miss_rate, "probability a visible landmark is missed")
      ->check(CLI::Range(0.0, 1.0));
  add_setting(cli, o, "--range", &SimConfig::range, "camera range [m]")->check(CLI::PositiveNumber);
  add_setting(cli, o, "--min-range", &SimConfig::min_range, "nearest detected landmark [m]")
      ->check(CLI::NonNegativeNumber);
  add_setting(cli, o, "--fov", &SimConfig::fov, "camera field of view [deg]")->check(CLI::Range(1e-3, 360.0));
}

SimConfig resolve_sim_config(const SimOptions& options) {
  SimConfig config = options.config_path.empty() ? SimConfig{} : load_sim_config(options.config_path);
  for (const auto& apply : options.overrides) apply(config);
  validate_sim_config(
      config, options.config_path.empty() ? "command line" : options.config_path + " with the command line");
  return config;
}

}  // namespace ilm
