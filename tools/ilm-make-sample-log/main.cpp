// ilm-make-sample-log: writes a simulated JSON-lines log (the format of tools/ilm-localize/log_io.hpp)
// for a robot walking one of the simulator's trajectories, with the paper's noise model
// (paper, "Simulation"):
//   - detections: the landmarks inside a 110 degree field of view and a range limit, each
//     coordinate perturbed by uniform +-0.5 m; optional misclassification, false positives, misses;
//   - odometry at 100 Hz whose integration drifts by uniform +-0.02 m and +-0.02 rad every 10 ms.
// Frames carry the true pose as "ground_truth" so ilm-localize can report its accuracy.
//
// The shipped tests/data/sample_log.jsonl was made with:
//   ilm-make-sample-log --shape rectangle --laps 1 --seed 7 > tests/data/sample_log.jsonl
#include <CLI/CLI.hpp>
#include <cmath>
#include <fstream>
#include <iostream>
#include <random>

#include "ilm/config/field_config.hpp"
#include "ilm/log/log_io.hpp"
#include "ilm/sim/camera.hpp"
#include "ilm/sim/odometry.hpp"
#include "ilm/sim/trajectory.hpp"

int main(int argc, char** argv) {
  using namespace ilm;
  CLI::App app{"Writes a simulated detection + odometry log with the paper's noise model."};
  std::string shape_name = "rectangle", field_path, out_path;
  double laps = 1.0, frame_rate = 20.0, odometry_rate = 100.0, odometry_noise = 0.02;
  bool no_odometry = false;
  unsigned seed = 1;
  sim::CameraModel camera;
  sim::DetectionNoise noise;
  sim::TrajectoryConfig trajectory_config;
  double fov_deg = 110.0;
  app.add_option("--shape", shape_name, "rectangle, c, x, zigzag or random_walk")
      ->check(CLI::IsMember({"rectangle", "c", "x", "zigzag", "random_walk"}));
  app.add_option("--field", field_path, "field YAML; default RoboCup AdultSize");
  app.add_option("--laps", laps, "laps of the trajectory")->check(CLI::PositiveNumber);
  app.add_option("--speed", trajectory_config.speed, "walking speed [m/s]")->check(CLI::PositiveNumber);
  app.add_option("--frame-rate", frame_rate, "detection frames per second")->check(CLI::PositiveNumber);
  app.add_option("--odometry-rate", odometry_rate, "odometry samples per second")->check(CLI::PositiveNumber);
  app.add_option("--odometry-noise", odometry_noise,
                 "uniform +- noise per 10 ms on position [m] and heading [rad]")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--no-odometry", no_odometry, "write detection frames only");
  app.add_option("--noise", noise.position_noise, "uniform +- noise on detections [m]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--misclassification", noise.misclassification_rate, "probability of a wrong type")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--false-positives", noise.false_positive_rate, "expected false detections per frame")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--miss-rate", noise.miss_rate, "probability a visible landmark is missed")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--range", camera.max_range, "camera range [m]")->check(CLI::PositiveNumber);
  app.add_option("--fov", fov_deg, "camera field of view [deg]")->check(CLI::Range(1.0, 360.0));
  app.add_option("--seed", seed, "random seed (the same seed gives the same log)");
  app.add_option("--out", out_path, "output file (standard output when omitted)");
  CLI11_PARSE(app, argc, argv);
  camera.fov_rad = fov_deg * M_PI / 180.0;
  trajectory_config.seed = seed;

  try {
    const FieldMap map = field_path.empty() ? FieldMap::from_dimensions(FieldDimensions::adult_size())
                                            : load_field_map(field_path);
    const auto shape = sim::trajectory_shape_from_string(shape_name);
    const sim::Trajectory trajectory = sim::Trajectory::make(*shape, map.dimensions(), trajectory_config);
    std::ofstream file;
    if (!out_path.empty()) file.open(out_path);
    std::ostream& out = out_path.empty() ? std::cout : file;

    std::mt19937 rng(seed);
    const sim::OdometryNoise odometry_model{odometry_noise, 0.01};
    const double duration = laps * trajectory.lap_duration();
    const double frame_dt = 1.0 / frame_rate, odometry_dt = 1.0 / odometry_rate;
    long next_frame = 0, next_odometry = 0;
    while (true) {
      const double t_frame = static_cast<double>(next_frame) * frame_dt;
      const double t_odometry = no_odometry ? INFINITY : static_cast<double>(next_odometry) * odometry_dt;
      const double t = std::min(t_frame, t_odometry);
      if (t > duration) break;
      const sim::TrajectorySample truth = trajectory.at(t);
      if (t_odometry <= t_frame) {
        const log::OdometryRecord r{t, sim::noisy_odometry(truth.velocity, odometry_dt, odometry_model, rng)};
        out << log::to_json(r).dump() << '\n';
        ++next_odometry;
        continue;
      }
      log::FrameRecord frame;
      frame.t = t;
      frame.landmarks = sim::observations_of(sim::observe(map, truth.pose, camera, noise, rng));
      frame.ground_truth = truth.pose;
      out << log::to_json(frame).dump() << '\n';
      ++next_frame;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ilm-make-sample-log: " << e.what() << '\n';
    return 1;
  }
}
