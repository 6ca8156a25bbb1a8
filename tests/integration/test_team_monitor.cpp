// The bench monitor watching a whole team: three simulated robots, each its own
// ilm-sim, ilm-perception, ilm-solver and ilm-fusion sharing team/pose in team1's partition, as
// real processes on one domain, and `ilm-monitor --team team1`. Its report.json must hold
// every robot of the team with the accuracy of its team/pose against its ground truth and the age
// of its newest pose as the monitor's reader holds it, and its figure must be written. A second
// monitor without --team on the same domain is the control that the team view is off by default.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "health_watch.hpp"
#include "pipeline_processes.hpp"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;
using test::ChildProcess;

constexpr int kDomain = test::domain(0);
const std::array<std::string, 3> kRobots = {"robot1", "robot2", "robot3"};

std::vector<std::string> robot_command(const std::string& service, const std::string& robot) {
  return test::team_robot_command(service, robot, kDomain);
}

std::vector<std::string> monitor_command(const std::string& out, bool team) {
  std::vector<std::string> argv{test::service_binary("ilm-monitor"),
                                "--domain",
                                std::to_string(kDomain),
                                "--robot-id",
                                "robot1",
                                "--no-live",
                                "--http",
                                "",
                                "--out",
                                out};
  if (team) argv.insert(argv.end(), {"--team", "team1"});
  return argv;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  return nlohmann::json::parse(in);
}

TEST(TeamMonitor, ReportHasEveryRobotsAccuracyAndPoseAgeAndTheFigureIsDrawn) {
  const TempDir dir;
  const std::string team_run = dir.path("team"), plain_run = dir.path("plain");
  auto monitor = std::make_unique<ChildProcess>(monitor_command(team_run, true));
  auto plain_monitor = std::make_unique<ChildProcess>(monitor_command(plain_run, false));
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_team_monitor");
  const test::HealthWatch health(participant);
  std::vector<std::unique_ptr<ChildProcess>> robots;
  std::vector<std::string> consumers;
  for (const char* service : {"ilm-fusion", "ilm-solver", "ilm-perception"})
    for (const std::string& robot : kRobots) {
      robots.push_back(std::make_unique<ChildProcess>(robot_command(service, robot)));
      consumers.push_back(std::string(service) + "-" + robot);  // its --process-name
    }
  // The consumers up before the first frame.
  ASSERT_TRUE(health.wait_for(consumers, 15s)) << "the robots' consumers did not start";
  for (const std::string& robot : kRobots)
    robots.push_back(std::make_unique<ChildProcess>(robot_command("ilm-sim", robot)));
  std::this_thread::sleep_for(18s);  // the subject: the monitors' report over an 18 s run

  // The monitors stop while the robots still share: the newest poses they hold are fresh.
  for (ChildProcess* m : {monitor.get(), plain_monitor.get()}) {
    ASSERT_TRUE(m->running()) << "a monitor died";
    m->signal(SIGTERM);
  }
  for (ChildProcess* m : {monitor.get(), plain_monitor.get()}) {
    const auto status = m->wait_for_exit(5s);
    ASSERT_TRUE(status.has_value()) << "a monitor did not stop on SIGTERM";
    EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << "monitor exit status " << *status;
  }
  for (auto& robot : robots) EXPECT_TRUE(robot->running()) << "a robot's process died during the run";
  robots.clear();

  const nlohmann::json report = read_json(team_run + "/report.json");
  ASSERT_FALSE(report.is_null()) << "no report.json in " << team_run;
  // The single-robot keys are still there (robot1, the --robot-id).
  EXPECT_GT(report["matched_states"].get<long>(), 500);
  EXPECT_LT(report["position_rmse_m"].get<double>(), 0.25);
  ASSERT_TRUE(report["team"].is_object()) << report["team"].dump();
  EXPECT_EQ(report["team"]["name"], "team1");
  const nlohmann::json& robots_report = report["team"]["robots"];
  ASSERT_EQ(robots_report.size(), kRobots.size()) << robots_report.dump();
  for (const std::string& robot : kRobots) {
    ASSERT_TRUE(robots_report.contains(robot)) << robot << " missing: " << robots_report.dump();
    const nlohmann::json& r = robots_report[robot];
    ASSERT_TRUE(r["position_rmse_m"].is_number()) << robot << ": " << r.dump();
    ASSERT_TRUE(r["latest_age_s"].is_number()) << robot << ": no pose held at the end: " << r.dump();
    ASSERT_TRUE(r["max_age_s"].is_number()) << robot << ": " << r.dump();
    EXPECT_LT(r["position_rmse_m"].get<double>(), 0.3) << robot;
    EXPECT_LT(r["max_position_error_m"].get<double>(), 1.5) << robot;
    EXPECT_TRUE(r["orientation_rmse_deg"].is_number()) << robot;
    EXPECT_LT(r["latest_age_s"].get<double>(), 0.3) << robot;
    EXPECT_GE(r["latest_age_s"].get<double>(), 0.0) << robot;
    EXPECT_LT(r["max_age_s"].get<double>(), 0.5) << robot;  // the reader forgets older ones
    // 10 Hz for about 16 s once localized; most of them with a truth at their stamp.
    EXPECT_GT(r["matched_poses"].get<long>(), 100) << robot;
    EXPECT_LT(r["unmatched_poses"].get<long>(), r["matched_poses"].get<long>() / 10) << robot;
    EXPECT_TRUE(r["localized"].get<bool>()) << robot;
    EXPECT_EQ(r["active_solver"], "ilm") << robot;
    EXPECT_GT(r["quality"].get<double>(), 0.0) << robot;
    EXPECT_LE(r["quality"].get<double>(), 1.0) << robot;
    // The robot's own view, as its fusion reports it: both teammates held at the end, and no
    // teammate pose it held during the run older than 0.3 s.
    EXPECT_EQ(r["teammates_held"].get<int>(), static_cast<int>(kRobots.size()) - 1)
        << robot << ": " << r.dump();
    EXPECT_LT(r["max_oldest_teammate_age_s"].get<double>(), 0.3) << robot << ": " << r.dump();
    std::printf("%s holds %d teammates, the oldest pose it held in the run %.3f s old\n", robot.c_str(),
                r["teammates_held"].get<int>(), r["max_oldest_teammate_age_s"].get<double>());
    std::printf(
        "%s: %ld team/pose matched, RMSE %.3f m (max %.3f m), heading RMSE %.2f deg, latest age %.3f s, "
        "max age %.3f s, quality %.2f\n",
        robot.c_str(), r["matched_poses"].get<long>(), r["position_rmse_m"].get<double>(),
        r["max_position_error_m"].get<double>(), r["orientation_rmse_deg"].get<double>(),
        r["latest_age_s"].get<double>(), r["max_age_s"].get<double>(), r["quality"].get<double>());
  }
  EXPECT_GT(report["counts"].value("team/pose", 0), 300);

  const std::string figure = team_run + "/trajectory.png";
  ASSERT_TRUE(std::filesystem::exists(figure)) << figure;
  EXPECT_GT(std::filesystem::file_size(figure), 0u);
  std::ifstream png(figure, std::ios::binary);
  char magic[4] = {};
  png.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");

  // run.mcap holds team/pose of every robot (read in the team's partition), decoded by
  // Foxglove's IDL parser and CDR reader from the schema in the file (tools/mcap-check).
  const std::string decoded_path = dir.path("decoded.json");
  const std::string check = "node " + std::string(ILM_SOURCE_DIR) + "/tools/mcap-check/check_mcap.mjs " +
                            team_run + "/run.mcap --decode > " + decoded_path + " 2>&1";
  ASSERT_EQ(std::system(check.c_str()), 0) << check;
  const nlohmann::json seen = read_json(decoded_path);
  bool team_channel = false;
  for (const nlohmann::json& c : seen["indexed"]["channels"])
    if (c["topic"] == "team/pose") {
      team_channel = true;
      EXPECT_EQ(c["schema"], "ilm::msg::TeamPose") << c.dump();
      EXPECT_EQ(c["metadata"]["dds_partition"], "team_team1") << c.dump();
    }
  ASSERT_TRUE(team_channel) << "no channel team/pose in the team monitor's run.mcap";
  std::map<std::string, long> recorded_team_poses;
  for (const nlohmann::json& m : seen["indexed"]["decoded"])
    if (m["topic"] == "team/pose") {
      const nlohmann::json& v = m["value"];
      EXPECT_EQ(v["team"], "team1") << v.dump();
      ++recorded_team_poses[v["robot_id"].get<std::string>()];
    }
  for (const std::string& robot : kRobots) {
    // 10 Hz for about 16 s: best effort on loopback loses few.
    EXPECT_GT(recorded_team_poses[robot], 120) << robot << "'s team/pose in run.mcap";
    std::printf("run.mcap: %ld team/pose of %s\n", recorded_team_poses[robot], robot.c_str());
  }

  // Without --team: no team reader, and the single-robot report as before.
  const nlohmann::json plain = read_json(plain_run + "/report.json");
  ASSERT_FALSE(plain.is_null()) << "no report.json in " << plain_run;
  EXPECT_TRUE(plain["team"].is_null()) << plain["team"].dump();
  EXPECT_FALSE(plain["counts"].contains("team/pose"));
  EXPECT_GT(plain["matched_states"].get<long>(), 500);
  const std::string plain_check = "node " + std::string(ILM_SOURCE_DIR) +
                                  "/tools/mcap-check/check_mcap.mjs " + plain_run + "/run.mcap > " +
                                  decoded_path + " 2>&1";
  ASSERT_EQ(std::system(plain_check.c_str()), 0) << plain_check;
  for (const nlohmann::json& c : read_json(decoded_path)["indexed"]["channels"])
    EXPECT_NE(c["topic"], "team/pose") << "a monitor without --team recorded team/pose";
}

}  // namespace
}  // namespace ilm
