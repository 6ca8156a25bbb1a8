#include "sim_service.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <csignal>

namespace ilm {
namespace {

SimFaults* g_faults = nullptr;  // for the signal handler: it only raises the flags

void on_fault_signal(int sig) {
  if (!g_faults) return;
  if (sig == SIGUSR1) ++g_faults->gap_requests;
  if (sig == SIGUSR2) ++g_faults->burst_requests;
  if (sig == SIGRTMIN) ++g_faults->steps_forward;
  if (sig == SIGRTMIN + 1) ++g_faults->steps_back;
}

void install_fault_signals(SimFaults& faults) {
  g_faults = &faults;
  struct sigaction action {};
  action.sa_handler = on_fault_signal;
  sigemptyset(&action.sa_mask);
  for (const int sig : {SIGUSR1, SIGUSR2, SIGRTMIN, SIGRTMIN + 1}) sigaction(sig, &action, nullptr);
  spdlog::warn("fault signals on (SIGUSR1 odometry gap {} s, SIGUSR2 burst {}, SIGRTMIN/+1 clock step {} s)",
               faults.odometry_gap, faults.burst, faults.clock_step);
}

}  // namespace

void add_fault_options(CLI::App& cli, SimFaults& faults, bool& enabled) {
  cli.add_flag("--fault-signals", enabled,
               "obey SIGUSR1 (odometry gap), SIGUSR2 (burst of late duplicates), SIGRTMIN / SIGRTMIN+1 "
               "(every stamp later / earlier by --fault-clock-step)");
  cli.add_option("--fault-odometry-gap", faults.odometry_gap, "[s] SIGUSR1's gap")->capture_default_str();
  cli.add_option("--fault-clock-step", faults.clock_step, "[s] SIGRTMIN's step")->capture_default_str();
  cli.add_option("--fault-burst", faults.burst,
                 "odometry samples SIGUSR2 writes again (and a fifth as frames)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
}

SimService::SimService(dds::Participant& participant, const FieldMap& map, const SimConfig& config,
                       const std::string& process_name, SimFaults* faults, int domain, bool camera_pose_whole)
    : app_(participant, map, config, process_name, camera_pose_whole) {
  if (faults) {
    app_.set_faults(faults);
    install_fault_signals(*faults);
  }
  spdlog::info("robot '{}' on domain {}: shape {}, seed {}, {} Hz {}, {} Hz odometry, {}", config.robot_id,
               domain, config.shape, config.seed, config.frame_rate,
               config.camera_mode ? "camera_detections" : "detections", config.odometry_rate,
               std::isfinite(app_.stop_time()) ? fmt::format("stopping at t={:.3f} s", app_.stop_time())
                                               : std::string("until SIGINT/SIGTERM"));
}

}  // namespace ilm
