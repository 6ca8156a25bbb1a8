// ilm-sim: the field simulator that stands in for the robot. A robot walks a trajectory (entering
// from its own touch line), its camera (110 degree field of view, range limit) sees the field's
// landmarks with the paper's noise, its state estimator reports noisy odometry. Publishes
// `detections`, `odometry`, `sim/ground_truth` and `health` (README, "Processes and topics"). In
// camera mode (camera_mode: true, config/deploy/sim_camera.yaml) it publishes `camera_detections`
// (pixels of a camera on a scanning head, docs/camera.md) instead of `detections`.
//
//   ilm-sim [--domain N] [--robot-id ID] [--field FILE] [--config FILE] [--shape NAME] [--speed V]
//           [--laps N | --duration S] [--frame-rate HZ] [--odometry-rate HZ] [--seed N]
//           [--noise M] [--misclassification P] [--false-positives N] [--miss-rate P]
//           [--range M] [--fov DEG] [--game-script FILE [--gamecontroller ADDRESS:PORT]]
//           [--out RUN_DIR | --resume-file PATH] [--resume-max-age S]
//           [--dds-profiles FILE] ...   (--help lists them all)
//
// Settings come from --config (config/services/sim.yaml), overridden by the command line.
#include <filesystem>
#include <stdexcept>

#include "ilm/config/field_config.hpp"
#include "ilm/config/runtime_files.hpp"
#include "sim_options.hpp"
#include "sim_service.hpp"

int main(int argc, char** argv) {
  using namespace ilm;
  ilm::dds::ServiceOptions defaults;
  defaults.process_name = "ilm-sim";
  ilm::dds::ServiceSpec spec{"ILM field simulator: a robot's detections, odometry and ground truth over DDS.",
                             ""};
  spec.duration_option = false;  // --robot-id and --duration are settings of its config (sim_options.hpp)
  ilm::dds::Service service(spec, defaults);
  SimOptions options;
  add_sim_options(service.cli(), options);
  bool fault_signals = false;
  static SimFaults faults;  // the signal handler's: lives as long as the process
  add_fault_options(service.cli(), faults, fault_signals);
  bool camera_pose_whole = false;
  service.cli().add_flag(
      "--camera-pose-whole", camera_pose_whole,
      "camera mode: publish each frame's camera pose (T_body_camera, from the measured head "
      "and torso angles) instead of the angles, for a perception without the robot file");
  std::string gamecontroller;
  service.cli().add_option("--gamecontroller", gamecontroller,
                           "ADDRESS:PORT: send the game script's GameController packets there by UDP "
                           "(e.g. 127.0.0.1:3838, where ilm-gamecontroller listens)");
  std::string resume_file, out_dir;
  double resume_max_age = 10.0;
  service.cli().add_option(
      "--resume-file", resume_file,
      "keep a resume point here and, restarted, resume the run from it (sim_resume.hpp); "
      "default: none, or in --out");
  service.cli().add_option("--out", out_dir,
                           "the run folder (ilm-launch's pass_out_dir): the resume point is kept there, so "
                           "that a restart within the run resumes it and a new run starts afresh");
  service.cli()
      .add_option("--resume-max-age", resume_max_age, "[s] an older resume point is ignored")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return service.run(argc, argv, [&](ilm::dds::ServiceContext& context) {
    const SimConfig config = resolve_sim_config(options);
    if (camera_pose_whole && !config.camera_mode)
      throw std::runtime_error("--camera-pose-whole needs camera_mode (--camera-mode or the config's key)");
    const FieldMap map = config.field.empty() ? FieldMap::from_dimensions(FieldDimensions::adult_size())
                                              : load_field_map(config.field);
    const ilm::dds::ServiceOptions& shared = context.options();
    auto sim =
        std::make_unique<SimService>(context.participant(), map, config, shared.process_name,
                                     fault_signals ? &faults : nullptr, shared.domain, camera_pose_whole);
    if (!gamecontroller.empty()) sim->send_game_packets(gamecontroller);
    if (resume_file.empty() && !out_dir.empty())
      resume_file =
          (std::filesystem::path(out_dir) / ("ilm-sim-" + safe_file_name(config.robot_id) + ".resume.json"))
              .string();
    sim->set_resume_file(resume_file, resume_max_age);
    return sim;
  });
}
