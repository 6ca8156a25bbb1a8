// ilm-log-player: plays a recorded JSON-lines log (docs/tools.md) onto DDS as one robot's
// `detections` and `odometry`, at the log's own pace or as fast as possible, then exits 0. It stands
// in for the robot as ilm-sim does, so that ilm-perception and everything after it run on a
// recording as they run live (docs/services.md, "ilm-log-player").
//
//   ilm-log-player LOG [--domain N] [--robot-id ID] [--dds-profiles FILE] [--duration S]
//                  [--process-name NAME] [--as-fast-as-possible] [--wait-for-subscriber S]
#include <memory>

#include "log_player_service.hpp"

int main(int argc, char** argv) {
  using namespace ilm;
  ilm::dds::ServiceOptions defaults;
  defaults.process_name = "ilm-log-player";
  ilm::dds::Service service(
      {"ILM log player: a recorded log -> one robot's detections and odometry over DDS.",
       "robot whose detections and odometry the log becomes"},
      defaults);
  CLI::App& cli = service.cli();
  PlayOptions play;
  cli.add_option("log", play.path,
                 "the JSON-lines log to play (ilm-monitor's log.jsonl, ilm-make-sample-log's)")
      ->required();
  cli.add_flag("--as-fast-as-possible", play.as_fast_as_possible,
               "play without the log's timing (best-effort readers may then miss samples)");
  cli.add_option("--wait-for-subscriber", play.wait_for_subscriber,
                 "wait up to S seconds for a detections reader before the first record")
      ->check(CLI::NonNegativeNumber);
  return service.run(argc, argv, [&](ilm::dds::ServiceContext& context) {
    auto log = std::make_unique<LogPlayer>(play.path);  // before DDS: a bad log fails fast
    return std::make_unique<LogPlayerService>(context.participant(), context.options(), std::move(log), play);
  });
}
