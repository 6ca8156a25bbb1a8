// ilm-fusion: the odometry/pose fusion process. Reads `odometry` and `pose_estimate`, publishes
// `fused_state` on every odometry sample and `health` every second (README, "Processes and topics").
// On start it resumes from the transient-local `fused_state` of its robot when a previous
// instance's writer still holds one.
//
//   ilm-fusion [--domain N] [--robot-id ID] [--config FILE] [--dds-profiles FILE]
//              [--buffer-seconds S] [--duration S]
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>

#include "fusion_app.hpp"
#include "ilm/config/localizer_config.hpp"
#include "ilm/dds/participant.hpp"
#include "ilm/dds/shutdown.hpp"

int main(int argc, char** argv) {
  using namespace ilm;
  ilm::dds::ShutdownSignal shutdown;  // before any thread exists
  CLI::App cli{"ILM fusion: odometry + pose_estimate -> fused_state over DDS."};
  int domain = 0;
  double duration = 0.0;
  std::string config_path, profiles = ilm::dds::default_profiles_path();
  FusionAppConfig app_config;
  cli.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->envname("ILM_DDS_DOMAIN");
  cli.add_option("--robot-id", app_config.robot_id, "robot whose samples to fuse")->envname("ILM_ROBOT_ID");
  cli.add_option("--config", config_path,
                 "localizer YAML (config/localizer/ilm.yaml, `ekf:`); default built-in");
  cli.add_option("--dds-profiles", profiles, "Fast DDS XML profiles (default: loopback only)")
      ->envname("ILM_DDS_PROFILES");
  cli.add_option("--buffer-seconds", app_config.buffer_seconds,
                 "odometry history [s] for replaying late pose estimates")
      ->check(CLI::Range(0.05, 30.0));
  cli.add_option("--duration", duration, "stop after S seconds (0: run until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(cli, argc, argv);
  spdlog::set_default_logger(spdlog::stderr_color_mt(app_config.process_name));

  try {
    const LocalizerConfig config =
        config_path.empty() ? LocalizerConfig{} : load_localizer_config(config_path);
    ilm::dds::Participant participant(domain, profiles, app_config.process_name);
    FusionApp app(participant, config.ekf, app_config);
    // A previous instance's last fused_state, if its writer still holds one, arrives within about
    // 0.5 s (each newer one replaces it); longer, up to 2 s, only while such a writer is matched
    // but its sample or this process's odometry is not here yet.
    const auto resume_start = std::chrono::steady_clock::now();
    bool stop_early = false;
    while (!(stop_early = shutdown.wait_for(std::chrono::milliseconds(50)))) {
      const auto waited = std::chrono::steady_clock::now() - resume_start;
      if (waited >= std::chrono::seconds(2) ||
          (waited >= std::chrono::milliseconds(500) && !app.previous_state_pending()))
        break;
    }
    app.close_resume_window();
    spdlog::info("fusing odometry and pose estimates of '{}' on domain {}{}", app_config.robot_id, domain,
                 app.resumed() ? ", resumed from the previous fused state" : "");
    const auto start = std::chrono::steady_clock::now();
    app.publish_health(msg::HEALTH_OK, "running");
    while (!stop_early && !shutdown.wait_for(std::chrono::milliseconds(1000))) {
      app.publish_health(msg::HEALTH_OK, "running");
      if (duration > 0.0 &&
          std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(duration))
        break;
    }
    app.publish_health(msg::HEALTH_STOPPING, "stopping");
    spdlog::info("stopping after {} fused states", app.published());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
