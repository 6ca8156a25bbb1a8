// ilm-monitor in the simulated pipeline: ilm-launch runs the processes of config/deploy/sim.yaml
// plus the monitor (from a deployment written here, with absolute config paths), and the run
// folder must hold a complete report.json, a log.jsonl that ilm-localize reads back, a PNG, and a
// run.mcap of every topic that the MCAP project's and Foxglove's own readers open and decode.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "child_process.hpp"
#include "ilm/core/evaluation/accuracy.hpp"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;

std::string deployment(const std::string& source) {
  const std::string c = source + "/config/";
  return "name: monitor_test\ndomain: 0\nduration: 0\nprocesses:\n"
         "  - command: ilm-fusion\n    args: [--config, " +
         c +
         "localizer/ilm.yaml]\n"
         "  - command: ilm-solver\n    args: [--config, " +
         c + "localizer/ilm.yaml, --field, " + c +
         "field/adult_size.yaml]\n"
         "  - command: ilm-perception\n    args: [--config, " +
         c +
         "services/perception.yaml]\n"
         "  - command: ilm-monitor\n    pass_out_dir: true\n    args: [--no-live, --http, \"\"]\n"
         "  - command: ilm-sim\n    args: [--config, " +
         c + "services/sim.yaml]\n    start_delay: 1.0\n";
}

/// A decoded TimeStamp {sec, nanosec} in whole milliseconds.
long long stamp_ms(const nlohmann::json& stamp) {
  return stamp["sec"].get<long long>() * 1000 + std::llround(stamp["nanosec"].get<double>() / 1e6);
}

TEST(MonitorService, ReportsRecordsAndDrawsASimulatedRun) {
  constexpr int kDomain = test::domain(0);
  const TempDir dir;
  const std::string deploy = dir.write("deploy.yaml", deployment(ILM_SOURCE_DIR));
  const std::string run = dir.path("run");
  test::ChildProcess launcher({test::tool_binary("ilm-launch"), deploy, "--duration", "20", "--domain",
                               std::to_string(kDomain), "--out", run});
  const auto status = launcher.wait_for_exit(60s);
  ASSERT_TRUE(status.has_value()) << "ilm-launch did not end after its 20 s";
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << "a process of the run died";

  std::ifstream report_file(run + "/report.json");
  ASSERT_TRUE(report_file) << "no report.json in " << run;
  const nlohmann::json report = nlohmann::json::parse(report_file);
  for (const char* key :
       {"position_rmse_m", "orientation_rmse_deg", "max_position_error_m", "latency_ms", "counts",
        "lost_reliable_samples", "fused_max_gap_ms", "processes", "solver_time_us"})
    EXPECT_TRUE(report.contains(key)) << "report.json has no " << key;
  for (const char* key : {"p50", "p99", "max"}) EXPECT_TRUE(report["latency_ms"].contains(key)) << key;
  for (const char* key : {"p50", "p99"}) EXPECT_TRUE(report["solver_time_us"].contains(key)) << key;
  for (const char* topic :
       {"detections", "landmarks", "odometry", "pose_estimate", "fused_state", "sim/ground_truth", "health"})
    EXPECT_GT(report["counts"].value(topic, 0), 0) << "no " << topic << " seen";
  EXPECT_GT(report["matched_states"].get<long>(), 500);
  EXPECT_LT(report["position_rmse_m"].get<double>(), 0.25);
  EXPECT_LT(report["latency_ms"]["p50"].get<double>(), 50.0);
  for (const char* process : {"ilm-fusion", "ilm-solver", "ilm-perception", "ilm-sim"})
    EXPECT_TRUE(report["processes"].contains(process)) << "no health of " << process;
  std::cout << "monitor report: " << report.dump() << "\n";

  // The recording reads back with the offline localizer: one output line per frame.
  const std::string localized = dir.path("localized.jsonl");
  const std::string command = test::tool_binary("ilm-localize") + " " + run + "/log.jsonl > " + localized +
                              " 2> " + dir.path("localize.err");
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream lines(localized);
  std::size_t frames = 0;
  for (std::string line; std::getline(lines, line);) frames += !line.empty();
  EXPECT_GT(frames, 100u);

  const std::string figure = run + "/trajectory.png";
  ASSERT_TRUE(std::filesystem::exists(figure));
  EXPECT_GT(std::filesystem::file_size(figure), 0u);
  std::ifstream png(figure, std::ios::binary);
  char magic[8] = {};
  png.read(magic, sizeof magic);
  EXPECT_EQ(std::string(magic, 8), std::string("\x89PNG\r\n\x1a\n", 8));

  // run.mcap: every topic, opened by the MCAP project's reader with every CRC checked, and every
  // message decoded by Foxglove's IDL parser and CDR reader from the schema stored in the file
  // (tools/mcap-check/check_mcap.mjs). The values are the run's: the fused poses against the
  // ground truth of the same recording give the report's accuracy.
  const std::string mcap = run + "/run.mcap";
  ASSERT_TRUE(std::filesystem::exists(mcap)) << "no run.mcap in " << run;
  const std::string decoded_path = dir.path("decoded.json");
  const std::string check = "node " + std::string(ILM_SOURCE_DIR) + "/tools/mcap-check/check_mcap.mjs " +
                            mcap + " --decode > " + decoded_path + " 2>&1";
  const int check_status = std::system(check.c_str());
  std::ifstream decoded_file(decoded_path);
  const std::string decoded_text((std::istreambuf_iterator<char>(decoded_file)),
                                 std::istreambuf_iterator<char>());
  ASSERT_EQ(check_status, 0) << check << ": " << decoded_text.substr(0, 2000);
  const nlohmann::json seen = nlohmann::json::parse(decoded_text);
  std::set<std::string> topics;
  for (const nlohmann::json& c : seen["indexed"]["channels"]) {
    topics.insert(c["topic"].get<std::string>());
    // Our topics in our IDL; the ROS view in ROS 2's (profile ros2's encodings).
    const bool ros_topic = c["topic"].get<std::string>().front() == '/';  // ROS 2 names start with '/'
    EXPECT_EQ(c["schemaEncoding"], ros_topic ? "ros2msg" : "omgidl") << c.dump();
    if (c["topic"] == "/ilm/pose") {
      EXPECT_EQ(c["schema"], "geometry_msgs/msg/PoseWithCovarianceStamped");
    }
  }
  EXPECT_TRUE(topics.count("/ilm/pose")) << "no ROS channel /ilm/pose in run.mcap";
  for (const char* topic : {"detections", "landmarks", "odometry", "pose_estimate", "fused_state",
                            "sim/ground_truth", "health", "control"})
    EXPECT_TRUE(topics.count(topic)) << "no channel " << topic << " in run.mcap";
  std::map<std::string, long> counts;
  std::map<long long, Pose2> truth;  // by stamp in ms, as the monitor matches them
  std::set<std::string> processes;
  for (const nlohmann::json& m : seen["indexed"]["decoded"]) {
    const std::string topic = m["topic"];
    const nlohmann::json& v = m["value"];
    ++counts[topic];
    const auto stamp = [&] { return stamp_ms(v["stamp"]); };
    const auto pose = [&] { return Pose2{v["pose"]["x"], v["pose"]["y"], v["pose"]["theta"]}; };
    if (topic == "sim/ground_truth") truth[stamp()] = pose();
    if (topic == "health") processes.insert(v["process"].get<std::string>());
  }
  AccuracyStats accuracy;
  // The recorder writes a fused_state's /ilm/pose with the state's own log time: the pair's key.
  std::map<std::string, const nlohmann::json*> fused_by_log_time;
  for (const nlohmann::json& m : seen["indexed"]["decoded"]) {
    if (m["topic"] != "fused_state" || !m["value"]["localized"].get<bool>()) continue;
    const nlohmann::json& v = m["value"];
    fused_by_log_time[m["logTime"].get<std::string>()] = &v;
    const auto it = truth.find(stamp_ms(v["stamp"]));
    if (it != truth.end())
      accuracy.add(Pose2{v["pose"]["x"], v["pose"]["y"], v["pose"]["theta"]}, it->second);
  }
  // /ilm/pose, decoded by Foxglove's .msg parser and ROS 2 CDR reader from the schema text in the
  // file: one message per localized fused_state, with its stamp, pose and covariance.
  long ros_poses = 0, matched_poses = 0;
  for (const nlohmann::json& m : seen["indexed"]["decoded"]) {
    if (m["topic"] != "/ilm/pose") continue;
    ++ros_poses;
    const nlohmann::json& v = m["value"];
    EXPECT_EQ(v["header"]["frame_id"], "map");
    const auto it = fused_by_log_time.find(m["logTime"].get<std::string>());
    if (it == fused_by_log_time.end()) continue;
    ++matched_poses;
    const nlohmann::json& f = *it->second;
    EXPECT_EQ(v["header"]["stamp"]["sec"], f["stamp"]["sec"]);
    EXPECT_EQ(v["header"]["stamp"]["nanosec"], f["stamp"]["nanosec"]);
    const nlohmann::json& p = v["pose"]["pose"];
    EXPECT_DOUBLE_EQ(p["position"]["x"].get<double>(), f["pose"]["x"].get<double>());
    EXPECT_DOUBLE_EQ(p["position"]["y"].get<double>(), f["pose"]["y"].get<double>());
    EXPECT_DOUBLE_EQ(p["position"]["z"].get<double>(), 0.0);
    const double yaw =
        2.0 * std::atan2(p["orientation"]["z"].get<double>(), p["orientation"]["w"].get<double>());
    EXPECT_NEAR(std::remainder(yaw - f["pose"]["theta"].get<double>(), 2.0 * M_PI), 0.0, 1e-9);
    // Row-major (x, y, z, roll, pitch, yaw) against our row-major (x, y, theta).
    const nlohmann::json& c6 = v["pose"]["covariance"];
    const nlohmann::json& c3 = f["covariance"];
    for (const auto& [ros, ours] :
         {std::pair{0, 0}, {1, 1}, {5, 2}, {6, 3}, {7, 4}, {11, 5}, {30, 6}, {31, 7}, {35, 8}})
      EXPECT_DOUBLE_EQ(c6[ros].get<double>(), c3[ours].get<double>()) << "covariance " << ros;
  }
  std::printf("run.mcap: /ilm/pose %ld messages, %ld matched a localized fused_state (of %zu)\n", ros_poses,
              matched_poses, fused_by_log_time.size());
  EXPECT_EQ(matched_poses, ros_poses);
  EXPECT_EQ(static_cast<std::size_t>(ros_poses), fused_by_log_time.size());

  // Our own reader and the offline localizer take run.mcap as they take log.jsonl: perception's
  // landmarks (the frames log.jsonl holds), the odometry, and the ground truth for the accuracy.
  const std::string from_mcap = dir.path("localized_mcap.jsonl");
  const std::string mcap_command = test::tool_binary("ilm-localize") + " --mcap " + mcap + " > " + from_mcap +
                                   " 2> " + dir.path("localize_mcap.err");
  ASSERT_EQ(std::system(mcap_command.c_str()), 0) << mcap_command;
  std::ifstream mcap_lines(from_mcap);
  std::size_t mcap_frames = 0;
  for (std::string line; std::getline(mcap_lines, line);) mcap_frames += !line.empty();
  std::ifstream mcap_summary(dir.path("localize_mcap.err"));
  const std::string summary((std::istreambuf_iterator<char>(mcap_summary)), std::istreambuf_iterator<char>());
  std::printf("ilm-localize --mcap run.mcap: %zu frames (log.jsonl %zu)\n%s", mcap_frames, frames,
              summary.c_str());
  EXPECT_NEAR(static_cast<double>(mcap_frames), static_cast<double>(frames),
              0.05 * static_cast<double>(frames));
  const std::size_t fused_at = summary.find("ILM + odometry EKF vs ground truth over ");
  ASSERT_NE(fused_at, std::string::npos) << summary;
  const std::size_t rmse_at = summary.find("position RMSE ", fused_at);
  EXPECT_LT(std::stod(summary.substr(rmse_at + 14)), 0.25) << summary;
  std::printf(
      "run.mcap: %zu messages decoded; fused_state %ld (report %ld), odometry %ld, health %ld; fused vs "
      "ground truth in the file: position RMSE %.3f m over %ld states\n",
      seen["indexed"]["decoded"].size(), counts["fused_state"], report["counts"].value("fused_state", 0L),
      counts["odometry"], counts["health"], accuracy.position_rmse(), accuracy.count());
  // The recorder's reliable fused_state reader got what the monitor's own did, give or take the
  // samples between the two readers' starts and ends.
  EXPECT_NEAR(static_cast<double>(counts["fused_state"]), report["counts"].value("fused_state", 0.0),
              0.05 * report["counts"].value("fused_state", 0.0));
  EXPECT_GT(accuracy.count(), 500);
  EXPECT_LT(accuracy.position_rmse(), 0.25);
  for (const char* process : {"ilm-fusion", "ilm-solver", "ilm-perception", "ilm-sim"})
    EXPECT_TRUE(processes.count(process)) << "no health of " << process << " in run.mcap";
}

}  // namespace
}  // namespace ilm
