#pragma once
// ilm-sim as a service of the shared skeleton (ilm/dds/service.hpp). The simulator keeps its own
// run loop (sim_app.hpp: ticks on a schedule computed from their index, not the skeleton's
// periodic tick), and its settings say when it stops (--laps or --duration of its config).
//
// Fault injection for tools/fault_matrix.sh (docs/robustness.md): with --fault-signals, SIGUSR1,
// SIGUSR2, SIGRTMIN and SIGRTMIN+1 raise SimFaults' flags; off by default, and then the signals
// keep their default action.

#include <CLI/CLI.hpp>

#include "ilm/dds/service.hpp"
#include "sim_app.hpp"

namespace ilm {

/// Adds --fault-signals and the faults' settings to `cli`; true in `enabled` when given.
void add_fault_options(CLI::App& cli, SimFaults& faults, bool& enabled);

class SimService : public dds::ServiceApplication {
 public:
  /// `faults`: installed as the signals' target (nullptr: no fault signals); must outlive the run.
  SimService(dds::Participant& participant, const FieldMap& map, const SimConfig& config,
             const std::string& process_name, SimFaults* faults, int domain, bool camera_pose_whole = false);
  void run(dds::ShutdownSignal& shutdown, double /*duration: the config's*/) override { app_.run(shutdown); }
  /// SimApp::send_game_packets.
  void send_game_packets(const std::string& target) { app_.send_game_packets(target); }
  /// SimApp::set_resume_file.
  void set_resume_file(const std::string& path, double max_age) { app_.set_resume_file(path, max_age); }

 private:
  SimApp app_;
};

}  // namespace ilm
