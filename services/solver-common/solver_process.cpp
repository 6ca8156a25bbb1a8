#include "solver_process.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>

#include "ilm/config/field_config.hpp"
#include "ilm/dds/shutdown.hpp"

namespace ilm {
namespace {

/// The command line, with the process's defaults in place.
struct SolverOptions {
  int domain = 0;
  double duration = 0.0;  ///< [s] 0: until SIGINT/SIGTERM
  std::string field_path, config_path, profiles = dds::default_profiles_path();
  SolverIdentity identity;
};

void add_options(CLI::App& cli, const SolverProcess& process, SolverOptions& o) {
  cli.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232))->envname("ILM_DDS_DOMAIN");
  cli.add_option("--robot-id", o.identity.robot_id, "robot whose frames to solve")->envname("ILM_ROBOT_ID");
  cli.add_option("--field", o.field_path, "field YAML; default RoboCup AdultSize");
  cli.add_option("--config", o.config_path, process.config_help);
  cli.add_option("--dds-profiles", o.profiles, "Fast DDS XML profiles (default: loopback only)")
      ->envname("ILM_DDS_PROFILES");
  cli.add_option("--solver-name", o.identity.solver_name, "name in pose_estimate.solver");
  cli.add_option("--process-name", o.identity.process_name, "name in health.process");
  cli.add_option("--strength", o.identity.strength, process.strength_help)->check(CLI::Range(0, 999));
  cli.add_option("--duration", o.duration, "stop after S seconds (0: run until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
}

/// `health` once a second (the monitor's liveness view) until a signal or the end of --duration.
void run_until_stopped(SolverNode& node, dds::ShutdownSignal& shutdown, double duration) {
  const auto start = std::chrono::steady_clock::now();
  node.publish_health(msg::HEALTH_OK, "running");
  while (!shutdown.wait_for(std::chrono::milliseconds(1000))) {
    node.publish_health(msg::HEALTH_OK, "running");
    if (duration > 0.0 && std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(duration))
      break;
  }
  node.publish_health(msg::HEALTH_STOPPING, "stopping");
  spdlog::info("stopping after {} frames", node.frames_solved());
}

}  // namespace

int run_solver_process(int argc, char** argv, const SolverProcess& process) {
  dds::ShutdownSignal shutdown;  // before any thread exists
  CLI::App cli{process.title};
  SolverOptions options;
  options.identity = process.defaults;
  add_options(cli, process, options);
  CLI11_PARSE(cli, argc, argv);
  const SolverIdentity& identity = options.identity;
  spdlog::set_default_logger(spdlog::stderr_color_mt(identity.process_name));

  try {
    const FieldMap map = options.field_path.empty() ? FieldMap::from_dimensions(FieldDimensions::adult_size())
                                                    : load_field_map(options.field_path);
    const LocalizerConfig config =
        options.config_path.empty() ? LocalizerConfig{} : load_localizer_config(options.config_path);
    dds::Participant participant(options.domain, options.profiles, identity.process_name);
    // The algorithm before the node, so that it outlives the node's readers that call it.
    const std::unique_ptr<SolverAlgorithm> algorithm =
        process.make_algorithm(SolverSetup{participant, map, config, identity});
    SolverNode node(participant, *algorithm, identity);
    spdlog::info("{} landmarks of '{}' on domain {}, ownership strength {}", process.describe(config),
                 identity.robot_id, options.domain, node.strength());
    run_until_stopped(node, shutdown, options.duration);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

}  // namespace ilm
