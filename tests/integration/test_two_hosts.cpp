// The robot and laptop deployments (config/deploy/robot.yaml, laptop.yaml) run for real on two
// hosts: network namespaces joined by a veth pair (network_namespaces.hpp), each host
// running its deployment through ilm-launch with config/dds/two_host.xml and its addresses in
// ILM_DDS_ADDRESS / ILM_DDS_PEERS. The robot's onboard recorder (its ilm-monitor) sees every
// topic of the robot, also while the link is down; its report.json is what the tests assert on:
// which solver fed fusion when, the gap at each switch, fused_state's longest gap, accuracy.
// Needs root: without it (or without namespace support) every test is reported as skipped, with
// the reason. Each test on its own domain and subnet 10.231.<domain>.0/24.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "network_namespaces.hpp"
#include "pipeline_processes.hpp"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using test::ChildProcess;
using test::HostPair;

double system_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// How the hosts discover each other: initial peers (config/dds/two_host.xml) or through
/// ilm-discovery-server on the laptop (two_host_discovery.xml).
enum class Discovery { Peers, Server };
constexpr int kServerPort = 11811;

/// [s] the laptop's deployment outlives the robot's by this much: otherwise the laptop's solver
/// stops first at the end of the run, and the robot's recorder ends on a switch to the onboard one.
constexpr double kLaptopOutlives = 1.5;

/// Both deployments on their hosts, for `duration` seconds (the laptop kLaptopOutlives longer),
/// with their run folders in `out`.
class TwoHostRun {
 public:
  TwoHostRun(HostPair& hosts, int domain, double duration, const TempDir& out,
             Discovery discovery = Discovery::Peers)
      : discovery_(discovery),
        hosts_(hosts),
        domain_(domain),
        robot_dir_(out.path("robot")),
        laptop_dir_(out.path("laptop")),
        robot_(launch(hosts.robot(), hosts.robot_address(), hosts.laptop_address(), "robot", robot_dir_,
                      domain, duration)),
        laptop_(std::make_unique<ChildProcess>(launch(hosts.laptop(), hosts.laptop_address(),
                                                      hosts.robot_address(), "laptop", laptop_dir_, domain,
                                                      duration + kLaptopOutlives))),
        duration_(duration) {}

  /// The laptop dies: SIGKILL for every process on it (its ilm-launch first, so nothing restarts).
  void kill_laptop() {
    laptop_->signal(SIGKILL);
    laptop_->wait_for_exit(std::chrono::milliseconds(1000));
    hosts_.kill_all(hosts_.laptop());
  }
  /// The laptop comes back: its deployment starts again, for `duration` seconds, in `dir`.
  void relaunch_laptop(double duration, const std::string& dir) {
    laptop_dir_ = dir;
    laptop_ = std::make_unique<ChildProcess>(launch(hosts_.laptop(), hosts_.laptop_address(),
                                                    hosts_.robot_address(), "laptop", laptop_dir_, domain_,
                                                    duration));
  }

  /// Waits for both launchers to end by themselves (their duration); true when both exited 0.
  bool finish() {
    const auto timeout = std::chrono::milliseconds(static_cast<int>(duration_ * 1000) + 15000);
    const auto robot = robot_.wait_for_exit(timeout), laptop = laptop_->wait_for_exit(timeout);
    return robot && laptop && WIFEXITED(*robot) && WEXITSTATUS(*robot) == 0 && WIFEXITED(*laptop) &&
           WEXITSTATUS(*laptop) == 0;
  }
  json robot_report() const { return read(robot_dir_ + "/report.json"); }
  json laptop_report() const { return read(laptop_dir_ + "/report.json"); }
  std::string logs() const { return text(robot_dir_ + ".log") + text(laptop_dir_ + ".log"); }

 private:
  static std::vector<std::string> launch(const std::string& ns, const std::string& address,
                                         const std::string& peer, const std::string& deployment,
                                         const std::string& dir, int domain, double duration) {
    // exec all the way down: the child's pid is ilm-launch's, so the test's SIGTERM reaches it.
    return {"/bin/sh", "-c",
            "exec " + test::ip_binary() + " netns exec " + ns + " env ILM_DDS_ADDRESS=" + address +
                " ILM_DDS_PEERS=" + peer + " " + test::tool_binary("ilm-launch") + " " +
                test::source_path("config/deploy/" + deployment + ".yaml") + " --domain " +
                std::to_string(domain) + " --duration " + std::to_string(duration) + " --out " + dir + " > " +
                dir + ".log 2>&1"};
  }
  static json read(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("no " + path);
    return json::parse(in);
  }
  static std::string text(const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  Discovery discovery_;
  HostPair& hosts_;
  int domain_;
  std::string robot_dir_, laptop_dir_;
  ChildProcess robot_;
  std::unique_ptr<ChildProcess> laptop_;
  double duration_;
};

/// The first switch to `solver` at or after `since` [s, system clock]: its delay after `since`
/// and the time without a pose estimate at it; nothing when there was none.
struct Switch {
  double delay_s, gap_ms;
};
std::optional<Switch> first_switch(const json& report, const std::string& solver, double since) {
  for (const json& change : report["pose_source_changes"])
    if (change["solver"] == solver && change["time"].get<double>() >= since)
      return Switch{change["time"].get<double>() - since, change["gap_ms"].get<double>()};
  return std::nullopt;
}
/// The solver feeding fusion at `time`.
std::string source_at(const json& report, double time) {
  std::string solver;
  for (const json& change : report["pose_source_changes"])
    if (change["time"].get<double>() <= time) solver = change["solver"];
  return solver;
}

/// [s] long enough for both hosts to discover each other, the simulator to start (1 s) and the
/// offboard solver to localize and own pose_estimate. A fixed time, not a wait on those: they
/// happen in the hosts' namespaces, out of this process's sight (the robot's report shows them
/// afterwards), and each run's timeline is fixed by ilm-launch --duration anyway.
constexpr double kSettle = 6.0;
constexpr double kMaxRmse = 0.25;  // [m] the product's bound over a run
/// [s] fused_state must keep flowing through every switch (odometry prediction): a gap as long as
/// the 200 ms deadline would mean fusion waited for a solver. Scheduling on this 2-core machine
/// alone gives gaps of a few odometry periods under ctest.
constexpr double kMaxFusedGapMs = 100.0;

class TwoHosts : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const auto why = test::namespaces_unavailable()) GTEST_SKIP() << "two-host test skipped: " << *why;
  }
  void expect_fed_through(const json& robot) {
    EXPECT_LT(robot["position_rmse_m"].get<double>(), kMaxRmse) << robot.dump(2);
    EXPECT_GT(robot["matched_states"].get<int>(), 200);
    EXPECT_LT(robot["fused_max_gap_ms"].get<double>(), kMaxFusedGapMs);
  }
};

TEST_F(TwoHosts, SteadyStateFeedsTheRobotsFusionFromTheLaptopsSolver) {
  constexpr int kDomain = test::domain(2);
  HostPair hosts(kDomain);
  TempDir out;
  TwoHostRun run(hosts, kDomain, 12.0, out);
  ASSERT_TRUE(run.finish()) << run.logs();
  const json robot = run.robot_report(), laptop = run.laptop_report();
  // After the start, the offboard solver fed fusion to the end (the onboard one may answer the
  // very first frame before the laptop's writer is matched).
  const auto& changes = robot["pose_source_changes"];
  ASSERT_FALSE(changes.empty()) << robot.dump(2);
  EXPECT_EQ(changes.back()["solver"], "ilm-offboard") << changes.dump();
  EXPECT_LE(changes.size(), 2u) << changes.dump();
  expect_fed_through(robot);
  // The laptop saw the robot's frames and its own solver answered them.
  EXPECT_GT(laptop["counts"]["landmarks"].get<int>(), 150) << laptop.dump(2);
  EXPECT_GT(laptop["processes"]["ilm-solver-offboard"]["published"].get<int>(), 150);
  const json& latency = robot["latency_ms"];
  std::printf(
      "two hosts, steady: RMSE %.3f m, %.2f deg; latency p50 %.2f ms p99 %.2f ms (observation to "
      "fused state through the laptop's solver)\n",
      robot["position_rmse_m"].get<double>(), robot["orientation_rmse_deg"].get<double>(),
      latency["p50"].get<double>(), latency["p99"].get<double>());
  EXPECT_LT(latency["p99"].get<double>(), 50.0);
}

TEST_F(TwoHosts, LinkCutFallsBackToTheOnboardSolverAndBack) {
  constexpr int kDomain = test::domain(3);
  constexpr double kCut = 3.0;  // [s]
  HostPair hosts(kDomain);
  TempDir out;
  TwoHostRun run(hosts, kDomain, kSettle + kCut + 5.0, out);
  std::this_thread::sleep_for(std::chrono::duration<double>(kSettle));
  const double cut_at = system_now();
  hosts.cut();
  std::this_thread::sleep_for(std::chrono::duration<double>(kCut));  // the subject: the link down kCut
  hosts.restore();
  const double restored_at = system_now();
  ASSERT_TRUE(run.finish()) << run.logs();
  const json robot = run.robot_report();
  EXPECT_EQ(source_at(robot, cut_at), "ilm-offboard") << robot["pose_source_changes"].dump();
  const auto to_onboard = first_switch(robot, "ilm-onboard", cut_at);
  const auto to_offboard = first_switch(robot, "ilm-offboard", restored_at);
  ASSERT_TRUE(to_onboard && to_onboard->delay_s < kCut) << robot["pose_source_changes"].dump();
  ASSERT_TRUE(to_offboard) << robot["pose_source_changes"].dump();
  std::printf(
      "two hosts, 3 s link cut: onboard solver after %.0f ms (gap %.0f ms), offboard again %.0f ms after "
      "the restore; fused_state max gap %.1f ms; RMSE %.3f m\n",
      to_onboard->delay_s * 1e3, to_onboard->gap_ms, to_offboard->delay_s * 1e3,
      robot["fused_max_gap_ms"].get<double>(), robot["position_rmse_m"].get<double>());
  EXPECT_LT(to_onboard->delay_s, 0.3);
  EXPECT_LT(to_offboard->delay_s, 1.0);
  expect_fed_through(robot);
}

TEST_F(TwoHosts, DeadLaptopFallsBackToTheOnboardSolverAndBack) {
  // The laptop's solver is SIGKILLed together with everything else on the laptop (a crash or a
  // pulled power cord): were only the solver killed, ilm-launch would restart it within the
  // 200 ms deadline and fusion would not need the onboard solver at all. After 3 s the laptop's
  // deployment starts again and its solver takes over again.
  constexpr int kDomain = test::domain(4);
  constexpr double kDown = 3.0, kAfter = 5.0;  // [s]
  HostPair hosts(kDomain);
  TempDir out;
  TwoHostRun run(hosts, kDomain, kSettle + kDown + kAfter, out);
  std::this_thread::sleep_for(std::chrono::duration<double>(kSettle));
  ASSERT_EQ(hosts.pids(hosts.laptop(), "ilm-solver").size(), 1u) << "the laptop runs one ilm-solver";
  const double killed_at = system_now();
  run.kill_laptop();
  std::this_thread::sleep_for(std::chrono::duration<double>(kDown));  // the subject: the laptop down kDown
  const double relaunched_at = system_now();
  run.relaunch_laptop(kAfter + kLaptopOutlives, out.path("laptop-again"));
  ASSERT_TRUE(run.finish()) << run.logs();
  const json robot = run.robot_report();
  EXPECT_EQ(source_at(robot, killed_at), "ilm-offboard") << robot["pose_source_changes"].dump();
  const auto to_onboard = first_switch(robot, "ilm-onboard", killed_at);
  const auto to_offboard = first_switch(robot, "ilm-offboard", relaunched_at);
  ASSERT_TRUE(to_onboard && to_onboard->delay_s < kDown) << robot["pose_source_changes"].dump();
  ASSERT_TRUE(to_offboard) << robot["pose_source_changes"].dump();
  std::printf(
      "two hosts, laptop SIGKILLed: onboard solver after %.0f ms (gap %.0f ms); relaunched, its solver "
      "fed fusion again %.0f ms after the launch; RMSE %.3f m\n",
      to_onboard->delay_s * 1e3, to_onboard->gap_ms, to_offboard->delay_s * 1e3,
      robot["position_rmse_m"].get<double>());
  EXPECT_LT(to_onboard->delay_s, 0.3);
  // The relaunch starts ilm-launch and the solver (about 0.3 s here) before the 1 s re-match.
  EXPECT_LT(to_offboard->delay_s, 2.0);
  expect_fed_through(robot);
}

TEST_F(TwoHosts, KilledLaptopSolverLeavesFusionWithoutEstimatesForUnder300ms) {
  // Only the laptop's solver is SIGKILLed: ilm-launch restarts it (restart: on-failure). Either
  // the restart beats the 200 ms deadline, or the onboard solver fills in until it is back; in
  // both cases fusion is never without an estimate for longer than the fallback's 300 ms.
  constexpr int kDomain = test::domain(0);
  HostPair hosts(kDomain);
  TempDir out;
  TwoHostRun run(hosts, kDomain, kSettle + 5.0, out);
  std::this_thread::sleep_for(std::chrono::duration<double>(kSettle));
  const auto solvers = hosts.pids(hosts.laptop(), "ilm-solver");
  ASSERT_EQ(solvers.size(), 1u) << "the laptop runs one ilm-solver";
  const double killed_at = system_now();
  ASSERT_EQ(::kill(solvers[0], SIGKILL), 0);
  ASSERT_TRUE(run.finish()) << run.logs();
  const json robot = run.robot_report();
  EXPECT_EQ(source_at(robot, killed_at), "ilm-offboard") << robot["pose_source_changes"].dump();
  EXPECT_EQ(robot["pose_source_changes"].back()["solver"], "ilm-offboard")
      << robot["pose_source_changes"].dump();
  std::printf(
      "two hosts, laptop solver SIGKILLed and restarted by ilm-launch: longest time without an estimate "
      "%.0f ms, %zu solver switches after the kill\n",
      robot["failover_gap_ms"].get<double>(),
      static_cast<std::size_t>(
          std::count_if(robot["pose_source_changes"].begin(), robot["pose_source_changes"].end(),
                        [&](const json& change) { return change["time"].get<double>() >= killed_at; })));
  EXPECT_LT(robot["failover_gap_ms"].get<double>(), 300.0);
  expect_fed_through(robot);
}

TEST_F(TwoHosts, TenPercentLossKeepsLocalizingAndShowsInTheMonitor) {
  constexpr int kDomain = test::domain(5);
  HostPair hosts(kDomain);
  hosts.add_loss(0.10);
  TempDir out;
  TwoHostRun run(hosts, kDomain, 16.0, out);
  ASSERT_TRUE(run.finish()) << run.logs();
  const json robot = run.robot_report(), laptop = run.laptop_report();
  expect_fed_through(robot);
  // The laptop's monitor counts the robot's frames that the link lost (best effort, no repair).
  const double lost = laptop["missed_frames"]["landmarks_fraction"].get<double>();
  std::printf(
      "two hosts, 10%% loss each way: the laptop missed %.1f %% of the landmarks frames; robot RMSE "
      "%.3f m, %zu solver switches, latency p50 %.2f ms p99 %.2f ms\n",
      100.0 * lost, robot["position_rmse_m"].get<double>(), robot["pose_source_changes"].size(),
      robot["latency_ms"]["p50"].get<double>(), robot["latency_ms"]["p99"].get<double>());
  EXPECT_GT(lost, 0.04) << laptop["missed_frames"].dump();
  EXPECT_LT(lost, 0.2) << laptop["missed_frames"].dump();
  // The robot's own recorder is on the robot: it misses nothing.
  EXPECT_LT(robot["missed_frames"]["landmarks_fraction"].get<double>(), 0.01)
      << robot["missed_frames"].dump();
}

TEST_F(TwoHosts, DiscoveryServerVariantFeedsTheRobotsFusionFromTheLaptopsSolver) {
  // The team-network profile: every process is a client of ilm-discovery-server on the laptop,
  // bound to the laptop's address.
  constexpr int kDomain = test::domain(1);
  HostPair hosts(kDomain);
  TempDir out;
  ChildProcess server({test::ip_binary(), "netns", "exec", hosts.laptop(), "env",
                       "ILM_DDS_ADDRESS=" + hosts.laptop_address(), test::tool_binary("ilm-discovery-server"),
                       "--domain", std::to_string(kDomain), "--port", std::to_string(kServerPort)});
  TwoHostRun run(hosts, kDomain, 12.0, out, Discovery::Server);
  ASSERT_TRUE(run.finish()) << run.logs();
  const json robot = run.robot_report();
  const auto& changes = robot["pose_source_changes"];
  ASSERT_FALSE(changes.empty()) << robot.dump(2);
  EXPECT_EQ(changes.back()["solver"], "ilm-offboard") << changes.dump();
  expect_fed_through(robot);
  std::printf(
      "two hosts through a discovery server: RMSE %.3f m; latency p50 %.2f ms p99 %.2f ms; %zu solver "
      "switches\n",
      robot["position_rmse_m"].get<double>(), robot["latency_ms"]["p50"].get<double>(),
      robot["latency_ms"]["p99"].get<double>(), changes.size());
}

}  // namespace
}  // namespace ilm
