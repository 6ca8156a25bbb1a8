#include "perception_component.hpp"

#include <memory>
#include <optional>
#include <stdexcept>

#include "ilm/config/perception_config.hpp"
#include "ilm/config/robot_config.hpp"
#include "perception_service.hpp"

namespace ilm {
namespace {

/// The command line's values, kept until the service is made from them.
struct PerceptionOptions {
  std::string config_path, robot_path;
  std::optional<double> min_confidence, min_range, max_range, max_age;
  std::string replay_path;
  bool as_fast_as_possible = false;
  double wait_for_subscriber = ReplayOptions{}.wait_for_subscriber;
  mcap_log::McapLogOptions recording;
};

}  // namespace

dds::Component perception_component() {
  dds::Component component;
  component.name = "perception";
  component.spec = {"ILM perception adapter: detections and camera_detections -> landmarks over DDS.",
                    "robot whose detections to filter"};
  component.process_name = "ilm-perception";
  component.declare = [](CLI::App& cli) -> dds::ServiceFactory {
    auto options = std::make_shared<PerceptionOptions>();
    PerceptionOptions& declared = *options;
    cli.add_option("--config", declared.config_path,
                   "perception YAML (config/services/perception.yaml); default built-in");
    cli.add_option(
        "--robot", declared.robot_path,
        "robot file (config/robot/) for camera_detections: the head-torso chain that frames giving "
        "head and torso angles need, and the sensor errors and projection limits; without it such "
        "frames are refused (counted as camera_no_robot) and frames with a whole camera pose use "
        "the AdultSize defaults");
    auto* replay_option = cli.add_option(
        "--replay", declared.replay_path,
        "replay an MCAP recording (ilm-monitor's run.mcap, a ROS 2 bag of soccer_vision_3d_msgs markings and "
        "goal posts, nav_msgs odometry) instead of reading detections: its frames filtered and published on "
        "landmarks at the recording's pace, its odometry on odometry; the process exits at its end");
    cli.add_option(
           "--replay-topic", declared.recording.topics,
           "with --replay: the channel(s) of frames; default: chosen by schema (ilm-localize --mcap's)")
        ->needs(replay_option);
    cli.add_option(
           "--replay-robot", declared.recording.robot_id,
           "with --replay: the recorded robot to replay (a team's recording); default: the first frame's")
        ->needs(replay_option);
    cli.add_flag("--as-fast-as-possible", declared.as_fast_as_possible,
                 "with --replay: without the recording's timing (best-effort readers may then miss samples)")
        ->needs(replay_option);
    cli.add_option("--wait-for-subscriber", declared.wait_for_subscriber,
                   "with --replay: wait up to S seconds for a landmarks reader before the first record")
        ->check(CLI::NonNegativeNumber)
        ->needs(replay_option);
    cli.add_option("--min-confidence", declared.min_confidence, "overrides min_confidence of --config");
    cli.add_option("--min-range", declared.min_range, "overrides min_range of --config [m]");
    cli.add_option("--max-range", declared.max_range, "overrides max_range of --config [m]");
    cli.add_option("--max-age", declared.max_age, "overrides max_age of --config [s]");
    return [options](dds::ServiceContext& context) -> std::unique_ptr<dds::ServiceApplication> {
      const PerceptionOptions& o = *options;
      ReplayOptions replay;
      replay.path = o.replay_path;
      replay.as_fast_as_possible = o.as_fast_as_possible;
      replay.wait_for_subscriber = o.wait_for_subscriber;
      DetectionFilterConfig filter =
          o.config_path.empty() ? DetectionFilterConfig{} : load_perception_config(o.config_path).filter;
      if (o.min_confidence) filter.min_confidence = *o.min_confidence;
      if (o.min_range) filter.min_range = *o.min_range;
      if (o.max_range) filter.max_range = *o.max_range;
      if (o.max_age) filter.max_age = *o.max_age;
      if (const std::string error = filter.validate(); !error.empty())
        throw std::runtime_error("invalid configuration (after command-line overrides): " + error);
      PerceptionAppConfig config{context.options().robot_id, context.options().process_name, {}, {}, false};
      if (o.robot_path.empty()) {
        config.projection = RobotConfig{}.projection();
      } else {
        const RobotConfig robot = load_robot_config(o.robot_path);
        config.projection = robot.projection();
        config.robot = camera::RobotDescription{robot.kinematics, robot.camera};
      }
      if (!replay.path.empty()) {
        config.replay = true;
        replay.replay = std::make_unique<McapReplay>(replay.path, o.recording);
      }
      return std::make_unique<PerceptionService>(context.participant(), filter, config, std::move(replay));
    };
  };
  return component;
}

}  // namespace ilm
