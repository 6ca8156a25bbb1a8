// Clean shutdown of every service: on SIGINT and on SIGTERM each process of the simulated pipeline
// (and on SIGTERM the composed one's ilm-node, config/deploy/sim_composed.yaml) exits with status 0 within 2
// s, leaves no Fast DDS shared-memory segment behind, and no sample was lost on the reliable topics while it
// ran. It holds the resource lock shm_segments (tests/CMakeLists.txt) with every test that SIGKILLs services:
// their killed processes leave orphaned segments that this test cannot tell from its own.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "ilm/dds/shm_segments.hpp"
#include "pipeline_processes.hpp"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;
using test::ChildProcess;

/// The signal, the deployment (config/deploy/<name>.yaml) and the test's domain index.
struct Case {
  int signal;
  const char* deployment;
  int domain_index;
};

class CleanShutdown : public ::testing::TestWithParam<Case> {};

TEST_P(CleanShutdown, EveryServiceExitsWithinTwoSecondsAndLeavesNoSharedMemory) {
  const int signal = GetParam().signal;
  const int domain = test::domain(GetParam().domain_index);
  const TempDir dir;
  const auto orphans = [] {
    const auto names = dds::orphaned_shm_segments("/dev/shm", std::chrono::seconds(0));
    return std::set<std::string>(names.begin(), names.end());
  };
  const std::set<std::string> orphans_before = orphans();
  {
    std::vector<std::pair<std::string, std::unique_ptr<ChildProcess>>> processes;
    // Every process of the deployment, in its order: the monitor first.
    for (const auto& [name, argv] :
         test::pipeline_commands(GetParam().deployment, domain, dir.path("run"), dir.path("fusion.json")))
      processes.emplace_back(name, std::make_unique<ChildProcess>(argv));
    std::this_thread::sleep_for(6s);  // the subject: a 6 s run, then every service's shutdown
    // Producers first, as ilm-launch does, so that no consumer misses a sample in flight.
    std::reverse(processes.begin(), processes.end());
    for (auto& [name, process] : processes) {
      ASSERT_TRUE(process->running()) << name << " died";
      const auto start = std::chrono::steady_clock::now();
      process->signal(signal);
      const auto status = process->wait_for_exit(2s);
      const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      ASSERT_TRUE(status.has_value()) << name << " still running 2 s after signal " << signal;
      EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << name << " exit status " << *status;
      std::cout << name << " stopped in " << took * 1e3 << " ms\n";
    }
  }
  std::set<std::string> leftovers;
  for (const std::string& name : orphans())
    if (!orphans_before.count(name)) leftovers.insert(name);
  EXPECT_TRUE(leftovers.empty()) << leftovers.size() << " shared-memory segment(s) left, e.g. "
                                 << *leftovers.begin();

  std::ifstream in(dir.path("run") + "/report.json");
  ASSERT_TRUE(in) << "the monitor wrote no report";
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report["lost_reliable_samples"].get<unsigned long long>(), 0u)
      << report["lost_reliable_samples_by_topic"].dump();
  const auto& counts = report["counts"];
  EXPECT_GT(counts["fused_state"].get<unsigned long long>(), 300u);
  // Every frame is answered on the reliable pose_estimate topic, but for the first few, which can
  // reach the monitor before the solver has discovered the perception adapter.
  const auto frames = counts["landmarks"].get<unsigned long long>();
  const auto estimates = counts["pose_estimate"].get<unsigned long long>();
  EXPECT_GT(frames, 60u);
  EXPECT_GE(estimates + 5, frames) << "pose estimates lost";
}

INSTANTIATE_TEST_SUITE_P(Signals, CleanShutdown,
                         ::testing::Values(Case{SIGINT, "sim", 0}, Case{SIGTERM, "sim", 1},
                                           Case{SIGTERM, "sim_composed", 2}),
                         [](const ::testing::TestParamInfo<Case>& param) {
                           return std::string(param.param.signal == SIGINT ? "Sigint" : "Sigterm") +
                                  (std::string(param.param.deployment) == "sim" ? "" : "Composed");
                         });

}  // namespace
}  // namespace ilm
