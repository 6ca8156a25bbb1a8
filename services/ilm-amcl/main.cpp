// ilm-amcl: the augmented Monte Carlo localization solver process (the paper's aMCL baseline),
// a drop-in for ilm-solver. Reads `landmarks`, `odometry` and `fused_state`, publishes
// `pose_estimate` (solver "amcl") and `health`; `control` swaps the primary solver (README,
// "Processes and topics"; issue 4). Run it beside ilm-solver as a backup: readers take the
// estimates of the strongest live solver (--strength) and fall back to the other within 250 ms.
//
//   ilm-amcl [--domain N] [--robot-id ID] [--field FILE] [--config FILE] [--dds-profiles FILE]
//            [--solver-name NAME] [--process-name NAME] [--strength N] [--duration S]
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>

#include "amcl_app.hpp"
#include "ilm/config/field_config.hpp"
#include "ilm/config/localizer_config.hpp"
#include "ilm/dds/participant.hpp"
#include "ilm/dds/shutdown.hpp"

int main(int argc, char** argv) {
  using namespace ilm;
  ilm::dds::ShutdownSignal shutdown;  // before any thread exists
  CLI::App cli{"aMCL solver: landmarks + odometry -> pose_estimate over DDS."};
  int domain = 0;
  double duration = 0.0;
  std::string field_path, config_path, profiles = ilm::dds::default_profiles_path();
  AmclAppConfig app_config;
  cli.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->envname("ILM_DDS_DOMAIN");
  cli.add_option("--robot-id", app_config.robot_id, "robot whose frames to solve")->envname("ILM_ROBOT_ID");
  cli.add_option("--field", field_path, "field YAML; default RoboCup AdultSize");
  cli.add_option("--config", config_path,
                 "localizer YAML (config/localizer/ilm.yaml, `amcl:`); default built-in");
  cli.add_option("--dds-profiles", profiles, "Fast DDS XML profiles (default: loopback only)")
      ->envname("ILM_DDS_PROFILES");
  cli.add_option("--solver-name", app_config.solver_name, "name in pose_estimate.solver");
  cli.add_option("--process-name", app_config.process_name, "name in health.process");
  cli.add_option("--strength", app_config.strength,
                 "pose_estimate ownership rank: the live solver with the highest is primary (ilm-solver: 20)")
      ->check(CLI::Range(0, 999));
  cli.add_option("--duration", duration, "stop after S seconds (0: run until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(cli, argc, argv);
  spdlog::set_default_logger(spdlog::stderr_color_mt(app_config.process_name));

  try {
    const FieldMap map = field_path.empty() ? FieldMap::from_dimensions(FieldDimensions::adult_size())
                                            : load_field_map(field_path);
    const LocalizerConfig config =
        config_path.empty() ? LocalizerConfig{} : load_localizer_config(config_path);
    ilm::dds::Participant participant(domain, profiles, app_config.process_name);
    AmclApp app(participant, map, config.amcl, app_config);
    spdlog::info("aMCL with {} particles on landmarks of '{}' on domain {}, ownership strength {}",
                 config.amcl.particles, app_config.robot_id, domain, app.strength());
    const auto start = std::chrono::steady_clock::now();
    app.publish_health(msg::HEALTH_OK, "running");
    while (!shutdown.wait_for(std::chrono::milliseconds(1000))) {
      app.publish_health(msg::HEALTH_OK, "running");
      if (duration > 0.0 &&
          std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(duration))
        break;
    }
    app.publish_health(msg::HEALTH_STOPPING, "stopping");
    spdlog::info("stopping after {} frames", app.frames_solved());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
