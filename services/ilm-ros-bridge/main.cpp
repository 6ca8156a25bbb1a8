// ilm-ros-bridge: one robot's localization as ROS 2 topics, and ROS 2 inputs as ours (docs/ros.md).
// Out: fused_state -> /ilm/pose, /ilm/status, /tf (map -> odom with --odom-frame). In: /initialpose
// -> control (set pose), /vision/markings and /vision/goalposts -> detections, /odom -> odometry.
//
//   ilm-ros-bridge [--domain N] [--robot-id ID] [--namespace NS] [--map-frame F] [--odom-frame F]
//                  [--body-frame F] [--unknown-confidence C] [--dds-profiles FILE] [--duration S]
//                  [--process-name NAME]
#include <stdexcept>

#include "ilm/ros/names.hpp"
#include "ros_bridge.hpp"

int main(int argc, char** argv) {
  ilm::dds::ServiceOptions defaults;
  defaults.process_name = "ilm-ros-bridge";
  ilm::dds::Service service({"ILM ROS 2 bridge: fused_state -> /ilm/pose, /ilm/status, /tf; /initialpose, "
                             "/vision/markings, /vision/goalposts, /odom -> control, detections, odometry.",
                             "robot whose topics to bridge"},
                            defaults);
  CLI::App& cli = service.cli();
  ilm::RosBridgeConfig config;
  std::string ros_namespace;
  cli.add_option("--namespace", ros_namespace,
                 "ROS namespace of this robot's topics (\"\" = none: /ilm/pose; robot1: /robot1/ilm/pose)");
  cli.add_option("--map-frame", config.map_frame, "frame_id of /ilm/pose; /initialpose must be in it")
      ->capture_default_str();
  cli.add_option("--odom-frame", config.odom_frame,
                 "the odometry frame of /odom's pose: publish /tf map -> it (empty: no /tf)");
  cli.add_option("--body-frame", config.vision.body_frame,
                 "frame_id the vision's markings and goal posts must be in (the robot's base_footprint)")
      ->capture_default_str();
  cli.add_option("--unknown-confidence", config.vision.unknown_confidence,
                 "confidence of a marking or goal post whose Confidence is -1 (unknown)")
      ->check(CLI::Range(0.0, 1.0).description("in (0, 1]"))
      ->capture_default_str();
  return service.run(argc, argv, [&](ilm::dds::ServiceContext& context) {
    const auto ns = ilm::ros::normalize_namespace(ros_namespace);
    if (!ns)
      throw std::runtime_error("--namespace '" + ros_namespace +
                               "': not a ROS namespace (names of letters, digits and _ separated by /)");
    if (!(config.vision.unknown_confidence > 0.0))
      throw std::runtime_error("--unknown-confidence must be in (0, 1]");
    if (config.map_frame.empty()) throw std::runtime_error("--map-frame must not be empty");
    config.ros_namespace = *ns;
    config.robot_id = context.options().robot_id;
    config.process_name = context.options().process_name;
    return std::make_unique<ilm::RosBridge>(context.participant(), config);
  });
}
