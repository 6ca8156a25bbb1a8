// ilm-sim: the field simulator that stands in for the robot. A robot walks a trajectory (entering
// from its own touch line), its camera (110 degree field of view, range limit) sees the field's
// landmarks with the paper's noise, its state estimator reports noisy odometry. Publishes
// `detections`, `odometry`, `sim/ground_truth` and `health` (README, "Processes and topics").
//
//   ilm-sim [--domain N] [--robot-id ID] [--field FILE] [--config FILE] [--shape NAME] [--speed V]
//           [--laps N | --duration S] [--frame-rate HZ] [--odometry-rate HZ] [--seed N]
//           [--noise M] [--misclassification P] [--false-positives N] [--miss-rate P]
//           [--range M] [--fov DEG] [--dds-profiles FILE] ...   (--help lists them all)
//
// Settings come from --config (config/services/sim.yaml), overridden by the command line.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "ilm/config/field_config.hpp"
#include "ilm/dds/participant.hpp"
#include "ilm/dds/shutdown.hpp"
#include "sim_app.hpp"
#include "sim_options.hpp"

int main(int argc, char** argv) {
  using namespace ilm;
  ilm::dds::ShutdownSignal shutdown;  // before any thread exists
  CLI::App cli{"ILM field simulator: a robot's detections, odometry and ground truth over DDS."};
  SimOptions options;
  add_sim_options(cli, options);
  CLI11_PARSE(cli, argc, argv);
  spdlog::set_default_logger(spdlog::stderr_color_mt(options.process_name));

  try {
    const SimConfig config = resolve_sim_config(options);
    const FieldMap map = config.field.empty() ? FieldMap::from_dimensions(FieldDimensions::adult_size())
                                              : load_field_map(config.field);
    ilm::dds::Participant participant(options.domain, options.profiles, options.process_name);
    SimApp app(participant, map, config, options.process_name);
    spdlog::info("robot '{}' on domain {}: shape {}, seed {}, {} Hz frames, {} Hz odometry, {}",
                 config.robot_id, options.domain, config.shape, config.seed, config.frame_rate,
                 config.odometry_rate,
                 std::isfinite(app.stop_time()) ? fmt::format("stopping at t={:.3f} s", app.stop_time())
                                                : std::string("until SIGINT/SIGTERM"));
    app.run(shutdown);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
