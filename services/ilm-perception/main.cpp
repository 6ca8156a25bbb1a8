// ilm-perception: the perception adapter. Reads `detections` (camera frame) of one robot, or replays
// a recorded log, filters them (common/core detection_filter.hpp) and publishes `landmarks` (body
// frame) and `health` (README, "Processes and topics").
//
//   ilm-perception [--domain N] [--robot-id ID] [--config FILE] [--dds-profiles FILE] [--duration S]
//                  [--process-name NAME]
//                  [--min-confidence C] [--min-range M] [--max-range M] [--max-age S]
//                  [--replay FILE [--as-fast-as-possible] [--wait-for-subscriber S]]
#include <optional>
#include <stdexcept>

#include "ilm/config/perception_config.hpp"
#include "perception_service.hpp"

int main(int argc, char** argv) {
  using namespace ilm;
  ilm::dds::ServiceOptions defaults;
  defaults.process_name = "ilm-perception";
  ilm::dds::Service service({"ILM perception adapter: detections (or a replayed log) -> landmarks over DDS.",
                             "robot whose detections to filter"},
                            defaults);
  CLI::App& cli = service.cli();
  std::string config_path;
  std::optional<double> min_confidence, min_range, max_range, max_age;
  ReplayOptions replay;
  cli.add_option("--config", config_path,
                 "perception YAML (config/services/perception.yaml); default built-in");
  cli.add_option("--min-confidence", min_confidence, "overrides min_confidence of --config");
  cli.add_option("--min-range", min_range, "overrides min_range of --config [m]");
  cli.add_option("--max-range", max_range, "overrides max_range of --config [m]");
  cli.add_option("--max-age", max_age, "overrides max_age of --config [s]");
  auto* replay_option = cli.add_option(
      "--replay", replay.path, "replay this JSON-lines log instead of reading detections; exits at its end");
  cli.add_flag("--as-fast-as-possible", replay.as_fast_as_possible, "replay without the log's timing")
      ->needs(replay_option);
  cli.add_option("--wait-for-subscriber", replay.wait_for_subscriber,
                 "replay: wait up to S seconds for a landmarks reader before the first record")
      ->check(CLI::NonNegativeNumber)
      ->needs(replay_option);
  return service.run(argc, argv, [&](ilm::dds::ServiceContext& context) {
    DetectionFilterConfig filter =
        config_path.empty() ? DetectionFilterConfig{} : load_perception_config(config_path).filter;
    if (min_confidence) filter.min_confidence = *min_confidence;
    if (min_range) filter.min_range = *min_range;
    if (max_range) filter.max_range = *max_range;
    if (max_age) filter.max_age = *max_age;
    if (const std::string error = filter.validate(); !error.empty())
      throw std::runtime_error("invalid configuration (after command-line overrides): " + error);
    std::unique_ptr<Replay> log;
    if (!replay.path.empty()) log = std::make_unique<Replay>(replay.path);  // before DDS: fail fast
    const PerceptionAppConfig config{context.options().robot_id, context.options().process_name, !log};
    return std::make_unique<PerceptionService>(context.participant(), filter, config, std::move(log), replay);
  });
}
