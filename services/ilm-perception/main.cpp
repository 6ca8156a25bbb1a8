// ilm-perception: the perception adapter. Reads `detections` (metric points in the camera frame)
// and `camera_detections` (pixels, the camera model and pose: projected onto the field with their
// covariances, docs/camera.md) of one robot, filters them (common/core detection_filter.hpp) and
// publishes `landmarks` (body frame) and `health` (docs/services.md, "ilm-perception"). A recorded
// log reaches it through ilm-log-player; an MCAP recording (ilm-monitor's run.mcap, a ROS 2 bag)
// through --replay FILE.mcap: its frames instead of the live topics, at their pace, and its odometry
// on `odometry` (docs/services.md, "ilm-perception --replay").
//
//   ilm-perception [--domain N] [--robot-id ID] [--config FILE] [--dds-profiles FILE] [--duration S]
//                  [--process-name NAME] [--robot FILE]
//                  [--min-confidence C] [--min-range M] [--max-range M] [--max-age S]
//                  [--replay FILE.mcap [--replay-topic T]... [--replay-robot ID] [--as-fast-as-possible]
//                   [--wait-for-subscriber S]]
#include <optional>
#include <stdexcept>

#include "ilm/config/perception_config.hpp"
#include "ilm/config/robot_config.hpp"
#include "perception_service.hpp"

int main(int argc, char** argv) {
  using namespace ilm;
  ilm::dds::ServiceOptions defaults;
  defaults.process_name = "ilm-perception";
  ilm::dds::Service service(
      {"ILM perception adapter: detections and camera_detections -> landmarks over DDS.",
       "robot whose detections to filter"},
      defaults);
  CLI::App& cli = service.cli();
  std::string config_path, robot_path;
  std::optional<double> min_confidence, min_range, max_range, max_age;
  ReplayOptions replay;
  mcap_log::McapLogOptions recording;
  cli.add_option("--config", config_path,
                 "perception YAML (config/services/perception.yaml); default built-in");
  cli.add_option("--robot", robot_path,
                 "robot file (config/robot/) for camera_detections: the head-torso chain that frames giving "
                 "head and torso angles need, and the sensor errors and projection limits; without it such "
                 "frames are refused (counted as camera_no_robot) and frames with a whole camera pose use "
                 "the AdultSize defaults");
  auto* replay_option = cli.add_option(
      "--replay", replay.path,
      "replay an MCAP recording (ilm-monitor's run.mcap, a ROS 2 bag of soccer_vision_3d_msgs markings and "
      "goal posts, nav_msgs odometry) instead of reading detections: its frames filtered and published on "
      "landmarks at the recording's pace, its odometry on odometry; the process exits at its end");
  cli.add_option("--replay-topic", recording.topics,
                 "with --replay: the channel(s) of frames; default: chosen by schema (ilm-localize --mcap's)")
      ->needs(replay_option);
  cli.add_option(
         "--replay-robot", recording.robot_id,
         "with --replay: the recorded robot to replay (a team's recording); default: the first frame's")
      ->needs(replay_option);
  cli.add_flag("--as-fast-as-possible", replay.as_fast_as_possible,
               "with --replay: without the recording's timing (best-effort readers may then miss samples)")
      ->needs(replay_option);
  cli.add_option("--wait-for-subscriber", replay.wait_for_subscriber,
                 "with --replay: wait up to S seconds for a landmarks reader before the first record")
      ->check(CLI::NonNegativeNumber)
      ->needs(replay_option);
  cli.add_option("--min-confidence", min_confidence, "overrides min_confidence of --config");
  cli.add_option("--min-range", min_range, "overrides min_range of --config [m]");
  cli.add_option("--max-range", max_range, "overrides max_range of --config [m]");
  cli.add_option("--max-age", max_age, "overrides max_age of --config [s]");
  return service.run(argc, argv, [&](ilm::dds::ServiceContext& context) {
    DetectionFilterConfig filter =
        config_path.empty() ? DetectionFilterConfig{} : load_perception_config(config_path).filter;
    if (min_confidence) filter.min_confidence = *min_confidence;
    if (min_range) filter.min_range = *min_range;
    if (max_range) filter.max_range = *max_range;
    if (max_age) filter.max_age = *max_age;
    if (const std::string error = filter.validate(); !error.empty())
      throw std::runtime_error("invalid configuration (after command-line overrides): " + error);
    PerceptionAppConfig config{context.options().robot_id, context.options().process_name, {}, {}, false};
    if (robot_path.empty()) {
      config.projection = RobotConfig{}.projection();
    } else {
      const RobotConfig robot = load_robot_config(robot_path);
      config.projection = robot.projection();
      config.robot = camera::RobotDescription{robot.kinematics, robot.camera};
    }
    if (!replay.path.empty()) {
      config.replay = true;
      replay.replay = std::make_unique<McapReplay>(replay.path, recording);
    }
    return std::make_unique<PerceptionService>(context.participant(), filter, config, std::move(replay));
  });
}
