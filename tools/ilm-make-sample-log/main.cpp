// ilm-make-sample-log: writes a simulated JSON-lines log (the format of common/recording/jsonl_log.hpp) of
// the robot ilm-sim simulates, offline and as fast as it can: the same settings (--config
// config/services/sim.yaml and the same options as ilm-sim) and the same seed give the same
// detections and odometry as ilm-sim publishes live (sim::SimulatedRobot). The paper's noise
// model (paper, "Simulation") is the default:
//   - detections: the landmarks inside a 110 degree field of view and a range limit, each
//     coordinate perturbed by uniform +-0.5 m; optional misclassification, false positives, misses;
//   - odometry at 100 Hz whose integration drifts by uniform +-0.02 m and +-0.02 rad every 10 ms.
// Frames carry the true pose as "ground_truth" so ilm-localize can report its accuracy. A log
// needs an end: without --laps or --duration (and none in the --config file) it is one lap after
// the walk in from the touch line.
//
// --camera (with --robot config/robot/<name>.yaml) writes camera frames instead: pixels of the
// landmarks a camera on the robot's scanning head sees, its intrinsics and the head and torso
// angles as the robot measures them (docs/camera.md); ilm-localize --robot FILE localizes them.
// --camera-pose-whole writes each frame's camera pose (from the measured angles) instead of the
// angles, so the log needs no robot file.
//
// The shipped tests/data/sample_log.jsonl was made with:
//   ilm-make-sample-log --shape rectangle --laps 1 --seed 7 > tests/data/sample_log.jsonl
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>

#include "ilm/camera/camera_pose.hpp"
#include "ilm/config/field_config.hpp"
#include "ilm/config/robot_config.hpp"
#include "ilm/config/sim_command_line.hpp"
#include "ilm/recording/jsonl_log.hpp"
#include "ilm/sim/simulated_robot.hpp"

int main(int argc, char** argv) {
  using namespace ilm;
  CLI::App app{"Writes a simulated detection + odometry log: ilm-sim's robot, offline."};
  SimCommandLine settings;
  settings.add_to(app);
  std::string out_path;
  bool no_odometry = false, camera_pose_whole = false;
  app.add_flag("--no-odometry", no_odometry, "write detection frames only");
  app.add_flag("--camera-pose-whole", camera_pose_whole,
               "camera mode: write each frame's camera pose instead of its head and torso angles");
  app.add_option("--out", out_path, "output file (standard output when omitted)");
  CLI11_PARSE(app, argc, argv);

  try {
    SimConfig config = settings.resolve();
    if (config.laps == 0.0 && config.duration == 0.0) config.laps = 1.0;
    const FieldMap map = config.field.empty() ? FieldMap::from_dimensions(FieldDimensions::adult_size())
                                              : load_field_map(config.field);
    sim::SimulatedRobot robot(map, config);
    std::optional<camera::RobotKinematics> kinematics;
    if (config.camera_mode) kinematics = load_robot_config(config.robot).kinematics;
    std::ofstream file;
    if (!out_path.empty()) file.open(out_path);
    std::ostream& out = out_path.empty() ? std::cout : file;
    while (!robot.finished()) {
      const sim::SimulatedInstant due = robot.next();
      const double t = static_cast<double>(due.t_ns) * 1e-9;
      // At a shared instant the odometry first: a reader integrates up to the frame's time.
      if (due.odometry && !no_odometry)
        out << recording::to_json(recording::OdometryRecord{t, *due.odometry}).dump() << '\n';
      if (due.frame) {
        recording::FrameRecord frame;
        frame.t = t;
        frame.landmarks = sim::observations_of(*due.frame);
        frame.ground_truth = due.truth.pose;
        out << recording::to_json(frame).dump() << '\n';
      }
      if (due.camera_frame) {
        recording::CameraFrameRecord frame;
        frame.t = t;
        frame.frame = due.camera_frame->reported;
        if (camera_pose_whole)
          frame.frame.camera_pose = camera::camera_pose_of(*kinematics, frame.frame.head, frame.frame.torso);
        frame.ground_truth = due.truth.pose;
        out << recording::to_json(frame).dump() << '\n';
      }
    }
    if (!out) throw std::runtime_error("cannot write " + (out_path.empty() ? "standard output" : out_path));
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ilm-make-sample-log: " << e.what() << '\n';
    return 1;
  }
}
