// Robustness of the service set as real processes over loopback DDS:
// any start order, a late joiner, fusion killed and restarted, garbage injected into a running
// pipeline. Each test on its own domain (test::domain).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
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
using test::pipeline_command;

std::unique_ptr<ChildProcess> start(const std::string& name, int domain, const std::string& state_file = "") {
  return std::make_unique<ChildProcess>(pipeline_command(name, domain, state_file));
}

TEST(Robustness, ProducersFirstStillLocalizesAndALateJoinerGetsTheLastStateAndEveryHealth) {
  constexpr int kDomain = test::domain(0);
  const TempDir dir;
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_robustness");
  test::PipelineObserver observer(participant);
  // The reverse of the deployment's order (config/deploy/sim.yaml, without the monitor): each
  // consumer joins after its producer is running.
  std::vector<std::string> names = test::deployment_processes("sim", {"ilm-monitor"});
  std::reverse(names.begin(), names.end());
  std::vector<std::unique_ptr<ChildProcess>> processes;
  for (const std::string& name : names) {
    processes.push_back(start(name, kDomain, dir.path("fusion.json")));
    // Running: its health (every service publishes one a second) has reached this participant.
    ASSERT_TRUE(test::wait_until([&] { return observer.health().count(name) > 0; }, 5s))
        << name << " not running";
  }
  ASSERT_TRUE(test::wait_until([&] { return observer.localized(); }, 10s)) << "never localized";
  std::this_thread::sleep_for(6s);  // the subject: the accuracy over 6 s of the run
  const AccuracyStats accuracy = observer.accuracy();
  EXPECT_GT(accuracy.count(), 300);
  EXPECT_LT(accuracy.position_rmse(), 0.25);

  // The robot stops: no more odometry, so fusion publishes nothing new from here on.
  processes[0]->signal(SIGTERM);
  ASSERT_TRUE(processes[0]->wait_for_exit(3s)) << "ilm-sim did not stop";
  // The last fused states in flight: an absence of new ones, which no condition can wait for.
  std::this_thread::sleep_for(500ms);
  const auto fused = observer.fused();
  ASSERT_FALSE(fused.empty());
  const test::PipelineObserver::Fused last = fused.back();

  // A late joiner: readers created now get the transient-local last sample of each writer.
  std::mutex mutex;
  std::optional<msg::FusedState> late_state;
  std::set<std::string> late_health;
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> late_fused(
      participant, "fused_state", [&](const msg::FusedState& s, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        late_state = s;
      });
  dds::Reader<msg::Health, msg::HealthPubSubType> late_health_reader(
      participant, "health", [&](const msg::Health& h, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        late_health.insert(std::string(h.process()));
      });
  const bool got_all = test::wait_until(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return late_state && late_health.count("ilm-perception") && late_health.count("ilm-solver") &&
               late_health.count("ilm-fusion");
      },
      3s);
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_TRUE(got_all) << "late joiner: fused_state " << late_state.has_value() << ", health of "
                       << late_health.size() << " processes";
  EXPECT_EQ(test::stamp_ms(late_state->stamp()), last.stamp_ms) << "not the last fused state";
  EXPECT_TRUE(late_state->localized());
  EXPECT_NEAR(late_state->pose().x(), last.pose.x, 1e-9);
  EXPECT_NEAR(late_state->pose().y(), last.pose.y, 1e-9);
}

TEST(Robustness, FusionKilledMidRunResumesFromItsCheckpointWhileTheSolverKeepsRunning) {
  constexpr int kDomain = test::domain(1);
  const TempDir dir;
  const std::string state_file = dir.path("fusion.json");
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_robustness");
  test::PipelineObserver observer(participant);
  std::map<std::string, std::unique_ptr<ChildProcess>> processes;
  for (const std::string& name : test::deployment_processes("sim", {"ilm-monitor"}))
    processes[name] = start(name, kDomain, state_file);
  ASSERT_TRUE(test::wait_until([&] { return observer.localized(); }, 10s)) << "never localized";
  std::this_thread::sleep_for(5s);  // the scenario: the robot walks 5 s before fusion is killed

  processes["ilm-fusion"]->signal(SIGKILL);
  ASSERT_TRUE(processes["ilm-fusion"]->wait_for_exit(2s));
  const std::size_t fused_before = observer.fused().size();
  const unsigned long long estimates_before = observer.estimates();
  // The solver does not depend on fusion being alive: it goes on with its own tracker.
  EXPECT_TRUE(test::wait_until([&] { return observer.estimates() > estimates_before + 10; }, 3s))
      << "the solver stopped answering frames";
  EXPECT_TRUE(processes["ilm-solver"]->running());

  processes["ilm-fusion"] = start("ilm-fusion", kDomain, state_file);
  ASSERT_TRUE(test::wait_until([&] { return observer.fused().size() > fused_before + 50; }, 10s))
      << "the restarted fusion does not publish";
  std::this_thread::sleep_for(6s);  // the subject: the accuracy over 6 s after the restart
  const auto fused = observer.fused();
  ASSERT_GT(fused.size(), fused_before);
  EXPECT_TRUE(fused[fused_before].localized) << "the restarted fusion began unlocalized";
  const auto health = observer.health();
  ASSERT_TRUE(health.count("ilm-fusion"));
  EXPECT_NE(health.at("ilm-fusion").detail.find("resumed from its checkpoint file"), std::string::npos)
      << health.at("ilm-fusion").detail;
  const AccuracyStats after = observer.accuracy(fused_before);
  // From one second after the restart on, the solver's estimates are fused again.
  std::size_t settled = fused_before;
  while (settled < fused.size() && fused[settled].arrival < fused[fused_before].arrival + 1.0) ++settled;
  const AccuracyStats after_settling = observer.accuracy(settled);
  EXPECT_GT(after.count(), 200);
  // Right after the restart the state is the checkpoint's, published with its covariance grown for
  // the time nobody fused (0.5 m/s), while the robot walked and turned on: over a metre off in
  // the first second, before the solver's estimates reach the new instance (docs/services.md).
  EXPECT_LT(after.max_position(), 1.5);
  EXPECT_GT(after_settling.count(), 300);
  EXPECT_LT(after_settling.position_rmse(), 0.15);
  EXPECT_LT(after_settling.max_position(), 0.5);
  std::cout << "restart: gap " << (fused[fused_before].arrival - fused[fused_before - 1].arrival) * 1e3
            << " ms; after it position RMSE " << after.position_rmse() << " m, max " << after.max_position()
            << " m; from 1 s after it RMSE " << after_settling.position_rmse() << " m, max "
            << after_settling.max_position() << " m\n";
  processes.clear();  // stopped cleanly; the killed instance's shared memory is ours to remove
  dds::remove_orphaned_shm_segments();
}

/// Writes malformed `landmarks` and `odometry` samples of robot1 into a running pipeline.
struct GarbageInjector {
  explicit GarbageInjector(dds::Participant& participant)
      : landmarks(participant, "landmarks"), odometry(participant, "odometry") {}

  void send(int k) {
    const double now = dds::now_seconds(), nan = std::numeric_limits<double>::quiet_NaN();
    msg::Landmarks frame;
    frame.robot_id("robot1");
    frame.frame_id(0);
    frame.stamp(dds::to_stamp(now));
    msg::LandmarkDetection o;
    o.type(msg::LANDMARK_X);
    o.x(2.0);
    o.y(1.0);
    o.confidence(1.0);
    std::vector<msg::LandmarkDetection> observations(4, o);
    switch (k % 4) {
      case 0:
        observations[1].x(nan);
        break;  // NaN position
      case 1:
        observations[2].y(1e9);
        break;  // absurd distance
      case 2:
        frame.stamp(dds::to_stamp(now + 1000.0));
        break;  // far future stamp
      case 3:
        frame.stamp(dds::to_stamp(now - 100.0));
        break;  // stale frame
    }
    frame.items(observations);
    landmarks.write(frame);
    msg::Odometry u;
    u.robot_id("robot1");
    u.stamp(dds::to_stamp(now));
    u.v_forward(0.1);
    switch (k % 4) {
      case 0:
        u.v_forward(nan);
        break;  // NaN velocity
      case 1:
        u.yaw_rate(1e6);
        break;  // absurd velocity
      case 2:
        u.stamp(dds::to_stamp(now - 100.0));
        break;  // timestamp going backwards
      case 3:
        u.stamp(dds::to_stamp(now + 1000.0));
        break;  // a jump into the future
    }
    odometry.write(u);
  }

  dds::Writer<msg::Landmarks, msg::LandmarksPubSubType> landmarks;
  dds::Writer<msg::Odometry, msg::OdometryPubSubType> odometry;
};

TEST(Robustness, GarbageOnLandmarksAndOdometryIsDroppedCountedInHealthAndHarmless) {
  constexpr int kDomain = test::domain(2);
  const TempDir dir;
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_robustness");
  test::PipelineObserver observer(participant);
  GarbageInjector garbage(participant);
  ChildProcess launcher({test::tool_binary("ilm-launch"), test::source_path("config/deploy/sim.yaml"),
                         "--duration", "22", "--domain", std::to_string(kDomain), "--out", dir.path("run")});
  ASSERT_TRUE(test::wait_until([&] { return observer.localized(); }, 12s)) << "never localized";
  ASSERT_TRUE(test::wait_until(
      [&] {
        const auto health = observer.health();
        return health.count("ilm-solver") && health.count("ilm-fusion");
      },
      5s))
      << "no health of the solver and fusion";
  const auto before = observer.health();
  const std::size_t fused_at_start = observer.fused().size();
  constexpr int kSamples = 200;  // of each topic, 4 s at 50 Hz
  for (int k = 0; k < kSamples; ++k) {
    garbage.send(k);
    std::this_thread::sleep_for(20ms);  // the garbage's rate: 50 Hz, beside the real samples
  }
  auto after = observer.health();
  const auto dropped = [&](const std::string& process) {
    return after.at(process).dropped - before.at(process).dropped;
  };
  // Best effort keep-last-1 readers may miss a few when a real sample arrives at the same time.
  // The counts come with the services' health, once a second.
  const bool counted = test::wait_until(
      [&] {
        after = observer.health();
        return dropped("ilm-solver") >= kSamples / 2 && dropped("ilm-fusion") >= kSamples / 2;
      },
      5s);
  EXPECT_TRUE(counted) << "solver: " << after.at("ilm-solver").detail
                       << "; fusion: " << after.at("ilm-fusion").detail;
  const AccuracyStats during = observer.accuracy(fused_at_start);
  EXPECT_GT(during.count(), 300);
  EXPECT_LT(during.max_position(), 0.6) << "garbage moved the pose";

  const auto status = launcher.wait_for_exit(30s);
  ASSERT_TRUE(status.has_value()) << "ilm-launch did not end";
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << "a process died";
  std::ifstream in(dir.path("run") + "/report.json");
  ASSERT_TRUE(in) << "no report";
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_LT(report["position_rmse_m"].get<double>(), 0.25);
  EXPECT_GT(report["malformed_samples"].get<unsigned long long>(), 0u) << "the monitor did not count them";
  std::cout << "garbage: solver dropped " << dropped("ilm-solver") << ", fusion dropped "
            << dropped("ilm-fusion") << "; max position error meanwhile " << during.max_position() << " m\n";
}

}  // namespace
}  // namespace ilm
