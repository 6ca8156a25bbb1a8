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
#include <csignal>

#include "ilm/config/field_config.hpp"
#include "ilm/dds/participant.hpp"
#include "ilm/dds/shutdown.hpp"
#include "sim_app.hpp"
#include "sim_options.hpp"

namespace {

ilm::SimFaults* g_faults = nullptr;  // for the signal handler: it only raises the flags

void on_fault_signal(int sig) {
  if (!g_faults) return;
  if (sig == SIGUSR1) ++g_faults->gap_requests;
  if (sig == SIGUSR2) ++g_faults->burst_requests;
  if (sig == SIGRTMIN) ++g_faults->steps_forward;
  if (sig == SIGRTMIN + 1) ++g_faults->steps_back;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ilm;
  ilm::dds::ShutdownSignal shutdown;  // before any thread exists
  CLI::App cli{"ILM field simulator: a robot's detections, odometry and ground truth over DDS."};
  SimOptions options;
  add_sim_options(cli, options);
  // Fault injection for tools/fault_matrix.sh (docs/robustness.md); off by default, and then the
  // signals keep their default action.
  bool fault_signals = false;
  static SimFaults faults;
  cli.add_flag("--fault-signals", fault_signals,
               "obey SIGUSR1 (odometry gap), SIGUSR2 (burst of late duplicates), SIGRTMIN / SIGRTMIN+1 "
               "(every stamp later / earlier by --fault-clock-step)");
  cli.add_option("--fault-odometry-gap", faults.odometry_gap, "[s] SIGUSR1's gap")->capture_default_str();
  cli.add_option("--fault-clock-step", faults.clock_step, "[s] SIGRTMIN's step")->capture_default_str();
  cli.add_option("--fault-burst", faults.burst,
                 "odometry samples SIGUSR2 writes again (and a fifth as frames)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  CLI11_PARSE(cli, argc, argv);
  spdlog::set_default_logger(spdlog::stderr_color_mt(options.process_name));

  try {
    const SimConfig config = resolve_sim_config(options);
    const FieldMap map = config.field.empty() ? FieldMap::from_dimensions(FieldDimensions::adult_size())
                                              : load_field_map(config.field);
    ilm::dds::Participant participant(options.domain, options.profiles, options.process_name);
    SimApp app(participant, map, config, options.process_name);
    if (fault_signals) {
      g_faults = &faults;
      app.set_faults(&faults);
      struct sigaction action {};
      action.sa_handler = on_fault_signal;
      sigemptyset(&action.sa_mask);
      for (const int sig : {SIGUSR1, SIGUSR2, SIGRTMIN, SIGRTMIN + 1}) sigaction(sig, &action, nullptr);
      spdlog::warn(
          "fault signals on (SIGUSR1 odometry gap {} s, SIGUSR2 burst {}, SIGRTMIN/+1 clock step {} s)",
          faults.odometry_gap, faults.burst, faults.clock_step);
    }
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
