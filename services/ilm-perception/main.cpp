// ilm-perception: the perception adapter. Reads `detections` (camera frame) of one robot, or replays
// a recorded log, filters them (common/core detection_filter.hpp) and publishes `landmarks` (body
// frame) and `health` (README, "Processes and topics").
//
//   ilm-perception [--domain N] [--robot-id ID] [--config FILE] [--dds-profiles FILE] [--duration S]
//                  [--process-name NAME]
//                  [--min-confidence C] [--min-range M] [--max-range M] [--max-age S]
//                  [--replay FILE [--as-fast-as-possible] [--wait-for-subscriber S]]
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <memory>
#include <optional>

#include "ilm/config/perception_config.hpp"
#include "ilm/dds/participant.hpp"
#include "ilm/dds/shutdown.hpp"
#include "perception_app.hpp"
#include "replay.hpp"

int main(int argc, char** argv) {
  using namespace ilm;
  using Clock = std::chrono::steady_clock;
  ilm::dds::ShutdownSignal shutdown;  // before any thread exists
  CLI::App cli{"ILM perception adapter: detections (or a replayed log) -> landmarks over DDS."};
  int domain = 0;
  double duration = 0.0, wait_for_subscriber = 2.0;
  std::string config_path, replay_path, profiles = ilm::dds::default_profiles_path();
  bool as_fast_as_possible = false;
  std::optional<double> min_confidence, min_range, max_range, max_age;
  PerceptionAppConfig app_config;
  cli.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->envname("ILM_DDS_DOMAIN");
  cli.add_option("--robot-id", app_config.robot_id, "robot whose detections to filter")
      ->envname("ILM_ROBOT_ID");
  cli.add_option("--config", config_path,
                 "perception YAML (config/services/perception.yaml); default built-in");
  cli.add_option("--dds-profiles", profiles, "Fast DDS XML profiles (default: loopback only)")
      ->envname("ILM_DDS_PROFILES");
  cli.add_option("--duration", duration, "stop after S seconds (0: run until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--process-name", app_config.process_name, "name in health.process (one per robot)")
      ->capture_default_str();
  cli.add_option("--min-confidence", min_confidence, "overrides min_confidence of --config");
  cli.add_option("--min-range", min_range, "overrides min_range of --config [m]");
  cli.add_option("--max-range", max_range, "overrides max_range of --config [m]");
  cli.add_option("--max-age", max_age, "overrides max_age of --config [s]");
  auto* replay_option = cli.add_option("--replay", replay_path,
                                       "replay this JSON-lines log instead of reading detections; "
                                       "exits at its end");
  cli.add_flag("--as-fast-as-possible", as_fast_as_possible, "replay without the log's timing")
      ->needs(replay_option);
  cli.add_option("--wait-for-subscriber", wait_for_subscriber,
                 "replay: wait up to S seconds for a landmarks reader before the first record")
      ->check(CLI::NonNegativeNumber)
      ->needs(replay_option);
  CLI11_PARSE(cli, argc, argv);
  spdlog::set_default_logger(spdlog::stderr_color_mt(app_config.process_name));

  try {
    DetectionFilterConfig filter =
        config_path.empty() ? DetectionFilterConfig{} : load_perception_config(config_path).filter;
    if (min_confidence) filter.min_confidence = *min_confidence;
    if (min_range) filter.min_range = *min_range;
    if (max_range) filter.max_range = *max_range;
    if (max_age) filter.max_age = *max_age;
    if (const std::string error = filter.validate(); !error.empty())
      throw std::runtime_error("invalid configuration (after command-line overrides): " + error);
    std::unique_ptr<Replay> replay;
    if (!replay_path.empty()) replay = std::make_unique<Replay>(replay_path);  // before DDS: fail fast
    app_config.read_detections = !replay;

    ilm::dds::Participant participant(domain, profiles, app_config.process_name);
    PerceptionApp app(participant, filter, app_config);
    if (replay) {
      spdlog::info("replaying {} ({} frames, {} odometry samples{}) as '{}' on domain {}", replay_path,
                   replay->frames(), replay->odometry_samples(),
                   as_fast_as_possible ? ", as fast as possible" : "", app_config.robot_id, domain);
      replay->start(app, as_fast_as_possible,
                    std::chrono::milliseconds(static_cast<long long>(wait_for_subscriber * 1000.0)));
    } else {
      spdlog::info("filtering detections of '{}' on domain {}", app_config.robot_id, domain);
    }
    const auto start = Clock::now();
    auto next_health = start;
    // Short waits so that the end of a replay is noticed quickly; health stays at one per second.
    while (!shutdown.wait_for(std::chrono::milliseconds(50))) {
      if (replay && replay->finished()) break;
      if (duration > 0.0 && Clock::now() - start >= std::chrono::duration<double>(duration)) break;
      if (Clock::now() >= next_health) {
        app.publish_health(msg::HEALTH_OK, "running");
        next_health += std::chrono::seconds(1);
      }
    }
    const bool replay_done = replay && replay->finished();
    if (replay) replay->stop();
    app.publish_health(msg::HEALTH_STOPPING, replay_done ? "replay finished" : "stopping");
    app.flush_health(std::chrono::milliseconds(500));  // the final counters reach the monitor
    spdlog::info("stopping after {} landmark frames", app.frames_published());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
