// ilm-localize: localizes a recorded log of landmark detections offline.
//
//   ilm-localize [LOG] [options]      LOG: JSON lines (see jsonl_log.hpp); standard input when omitted
//
// Writes one JSON line per frame to standard output and an accuracy summary to standard error
// (accuracy only where the log carries ground truth). When the log carries odometry, the frames are
// also fused with it in the paper's EKF ("Filtering") and the fused pose is reported beside ILM's.
// `--solver amcl` localizes the same log with the augmented Monte Carlo localization baseline
// (paper, "Field Test"; the config file's amcl: section) fed by the log's odometry and frames.
// `--fusion ekf|particle` fuses with the fusion service's filters instead of the in-order EKF
// (InOrderEkfFusion): EkfFusion or ParticleFusion (the config file's fusion: section).
// `--tracker off` is plain mode: the paper's framework without the tracker's rules (every ILM fix
// taken, the last fix the next guess; tracker.enabled in the config file), to compare the two.
// Camera frames (pixels, docs/camera.md) are projected into landmarks with the camera model first:
// `--robot FILE` (config/robot/) gives the chain for head + torso angles, the intrinsics a frame
// leaves out, the sensor errors the points' covariances come from and the projection's limits.
// `--point-weights unit` fits with the confidences alone, ignoring those covariances.
// `--mcap FILE` reads an MCAP recording instead (ilm-monitor's run.mcap, a ROS 2 bag): its frames,
// camera frames, odometry and ground truth decoded from the channels' CDR (ilm_mcap_log; `--topic`
// names the frame channels, `--robot-id` the robot of a team's recording).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ilm/config/field_config.hpp"
#include "ilm/config/localizer_config.hpp"
#include "ilm/config/robot_config.hpp"
#include "localize_session.hpp"
#ifdef ILM_LOCALIZE_MCAP
#include "ilm/mcap_log/mcap_log.hpp"
#endif

namespace {

using namespace ilm;

std::optional<Pose2> parse_pose_argument(const std::string& text) {
  Pose2 p;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> p.x >> c1 >> p.y >> c2 >> p.theta) || c1 != ',' || c2 != ',' || !p.is_finite())
    return std::nullopt;
  in >> std::ws;
  if (!in.eof()) return std::nullopt;
  return p;
}

void print_map(const FieldMap& map) {
  for (const auto& l : map.landmarks())
    std::cout << nlohmann::json{{"id", l.id},
                                {"name", map.name(l.id)},
                                {"type", std::string(to_string(l.type))},
                                {"x", l.p_world.x()},
                                {"y", l.p_world.y()}}
                     .dump()
              << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Localizes a JSON-lines log of landmark detections with Iterative Landmark Matching."};
  std::string log_path, field_path, config_path, initial_text,
      method = "ilm", matching, estimator, fuse = "auto", solver = "ilm", fusion_filter, tracker, robot_path,
      point_weights;
  std::string mcap_path, robot_id;
  std::vector<std::string> topics;
  int max_iterations = 0;
  double max_match_distance = -1.0;
  bool show_map = false, quiet = false;
  app.add_option("log", log_path, "JSON-lines log to localize (standard input when omitted)");
  app.add_option("--field", field_path, "field YAML (config/field/); default: RoboCup AdultSize");
  app.add_option("--config", config_path,
                 "solver YAML (config/localizer/ilm.yaml); default: built-in defaults");
  app.add_option("--initial", initial_text,
                 "initial pose X,Y,THETA [m, m, rad]; default: global localization");
  app.add_option("--solver", solver,
                 "ilm (the paper's framework) or amcl (augmented Monte Carlo localization baseline)")
      ->check(CLI::IsMember({"ilm", "amcl"}));
  app.add_option("--method", method, "ilm (optimal assignment) or icp (nearest neighbour)")
      ->check(CLI::IsMember({"ilm", "icp"}));
  app.add_option("--max-iterations", max_iterations, "match-and-estimate steps per frame (1 = no iteration)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--matching", matching, "separate, identical or both (paper, Data Association)")
      ->check(CLI::IsMember({"separate", "identical", "both"}));
  app.add_option("--estimator", estimator, "kabsch or dlt")->check(CLI::IsMember({"kabsch", "dlt"}));
  app.add_option("--max-match-distance", max_match_distance, "gating distance [m]; 0 = no gating")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--fuse", fuse, "fuse odometry in an EKF: auto (when the log has odometry), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  app.add_option("--fusion", fusion_filter,
                 "fuse with a PoseFusion filter: ekf (EkfFusion) or particle (ParticleFusion, the config "
                 "file's fusion.particle); default: the built-in EKF, or particle when the config file's "
                 "fusion.filter says so")
      ->check(CLI::IsMember({"ekf", "particle"}));
  app.add_option(
         "--tracker", tracker,
         "on: the tracker's rules (gates, lost state, relocalization); off: plain mode, every ILM fix "
         "taken and the next guess (the paper's framework alone); default: the config file's "
         "tracker.enabled (on)")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--robot", robot_path,
                 "robot file (config/robot/) for camera frames: the head-torso chain, intrinsics, sensor "
                 "errors; default: no chain, the built-in errors");
  app.add_option(
         "--point-weights", point_weights,
         "covariance: weight each projected point by its propagated covariance; unit: confidence only; "
         "default: the config file's covariance_weighting (true)")
      ->check(CLI::IsMember({"covariance", "unit"}));
  auto* mcap_option = app.add_option(
      "--mcap", mcap_path,
      "MCAP recording to localize instead of a JSON-lines log: ilm-monitor's run.mcap (landmarks or "
      "detections, camera_detections, odometry, sim/ground_truth) or a ROS 2 bag "
      "(soccer_vision_3d_msgs MarkingArray and GoalpostArray, nav_msgs Odometry)");
  app.add_option("--topic", topics,
                 "with --mcap: the channel(s) whose messages are the frames; default: chosen by schema "
                 "(perception's landmarks when recorded, else detections and camera_detections)")
      ->needs(mcap_option);
  app.add_option("--robot-id", robot_id, "with --mcap: the robot to read; default: the first frame's")
      ->needs(mcap_option);
  app.add_flag("--print-map", show_map, "print the landmark map as JSON lines and exit");
  app.add_flag("--quiet", quiet, "no summary on standard error");
  CLI11_PARSE(app, argc, argv);
  // Standard output carries the JSON lines; every diagnostic goes to standard error.
  spdlog::set_default_logger(spdlog::stderr_color_mt("ilm-localize"));
  spdlog::set_pattern("%n: %^%l%$: %v");

  try {
    const FieldMap map = field_path.empty() ? FieldMap::from_dimensions(FieldDimensions::adult_size())
                                            : load_field_map(field_path);
    if (show_map) {
      print_map(map);
      return 0;
    }
    LocalizerConfig loaded = config_path.empty() ? LocalizerConfig{} : load_localizer_config(config_path);
    if (!tracker.empty()) loaded.tracker.enabled = tracker == "on";
    IlmConfig config = loaded.solver;
    if (method == "icp") config.association = Association::NearestNeighbour;
    if (max_iterations > 0) config.max_iterations = max_iterations;
    if (!matching.empty())
      config.matching = matching == "separate"    ? MatchingMode::Separate
                        : matching == "identical" ? MatchingMode::Identical
                                                  : MatchingMode::Both;
    if (!estimator.empty())
      config.estimator = estimator == "dlt" ? PoseEstimator::Dlt : PoseEstimator::Kabsch;
    if (max_match_distance >= 0.0) config.max_match_distance = max_match_distance;
    if (!point_weights.empty()) config.covariance_weighting = point_weights == "covariance";
    CameraInput camera_input;
    if (robot_path.empty()) {
      camera_input.projection = RobotConfig{}.projection();
    } else {
      const RobotConfig robot = load_robot_config(robot_path);
      camera_input.projection = robot.projection();
      camera_input.robot = camera::RobotDescription{robot.kinematics, robot.camera};
    }

    std::optional<Pose2> initial;
    if (!initial_text.empty() && !(initial = parse_pose_argument(initial_text))) {
      spdlog::error("--initial: expected X,Y,THETA as three finite numbers, got '{}'", initial_text);
      return 2;
    }
    if (!mcap_path.empty() && !log_path.empty()) {
      spdlog::error("give a JSON-lines log or --mcap FILE, not both");
      return 2;
    }
    std::vector<recording::Record> mcap_records;
    if (!mcap_path.empty()) {
#ifdef ILM_LOCALIZE_MCAP
      const mcap_log::McapLog log = mcap_log::read_mcap_log(mcap_path, {topics, robot_id});
      std::string from;
      for (const std::string& topic : log.frame_topics) from += (from.empty() ? "" : ", ") + topic;
      spdlog::info("{}: {} records of robot '{}' (frames from {}), {} ground truth samples", mcap_path,
                   log.records.size(), log.robot_id, from, log.truth_samples);
      if (log.malformed > 0)
        spdlog::warn("{}: {} messages did not decode, left out", mcap_path, log.malformed);
      if (log.other_robots > 0)
        spdlog::info("{}: {} messages of other robots left out (--robot-id picks one)", mcap_path,
                     log.other_robots);
      if (log.ros_dropped > 0)
        spdlog::warn("{}: {} ROS vision items refused (wrong frame, bad values: ilm_ros's drops)", mcap_path,
                     log.ros_dropped);
      if (log.truncation) spdlog::warn("{} (every complete message before it is read)", *log.truncation);
      mcap_records = std::move(log.records);
#else
      spdlog::error("--mcap: this ilm-localize was built without the DDS types (ILM_BUILD_SERVICES=OFF)");
      return 2;
#endif
    }
    std::ifstream file;
    if (!log_path.empty()) {
      file.open(log_path);
      if (!file) {
        spdlog::error("{}: cannot open the log for reading", log_path);
        return 1;
      }
    }
    LogInput input;
    input.in = log_path.empty() ? &std::cin : &file;
    input.source = !mcap_path.empty() ? mcap_path : log_path.empty() ? "<stdin>" : log_path;
    if (!mcap_path.empty()) input.records = &mcap_records;
    const FusionMode fusion = fuse == "on"    ? FusionMode::On
                              : fuse == "off" ? FusionMode::Off
                                              : FusionMode::Auto;
    SessionSummary summary;
    if (solver == "amcl") {
      AmclSession session(map, loaded.amcl, initial, camera_input);
      summary = session.run(input, std::cout);
    } else {
      // The built-in EKF unless --fusion (or the config file's fusion.filter: particle) asks for a
      // PoseFusion filter.
      std::optional<PoseFusionConfig> filter;
      if (!fusion_filter.empty() || loaded.fusion.filter == FusionFilter::Particle) {
        filter = pose_fusion_config(loaded);
        if (!fusion_filter.empty()) filter->filter = *fusion_filter_from_string(fusion_filter);
      }
      LocalizeSession session(map, config, loaded.tracker, loaded.ekf, initial, fusion, filter, camera_input);
      summary = session.run(input, std::cout);
    }
    if (!quiet) print_summary(summary, std::cerr);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
