// ilm-monitor in the simulated pipeline: ilm-launch runs the processes of config/deploy/sim.yaml
// plus the monitor (from a deployment written here, with absolute config paths), and the run
// folder must hold a complete report.json, a log.jsonl that ilm-localize reads back and a PNG.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "child_process.hpp"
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
         "  - command: ilm-monitor\n    pass_out_dir: true\n    args: [--no-live]\n"
         "  - command: ilm-sim\n    args: [--config, " +
         c + "services/sim.yaml]\n    start_delay: 1.0\n";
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
}

}  // namespace
}  // namespace ilm
