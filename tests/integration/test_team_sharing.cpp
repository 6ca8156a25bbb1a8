// Team sharing: three simulated robots, each its own ilm-sim, ilm-perception,
// ilm-solver and ilm-fusion as real processes on one domain, publish team/pose; this test
// holds each robot's view of its teammates (ilm::dds::TeammatePoses with that robot's id, what a
// behaviour process on the robot would use) and checks that every teammate is held, fresh and
// where the simulator says it is; that a robot whose fusion is killed drops out of its
// teammates' view after the lifespan; and that a writer of another team's partition on the same
// domain is never seen. The deployment config/deploy/sim_team.yaml runs through
// ilm-launch on a domain of its own. The QoS of team/pose is checked as loaded from config/dds/topics.xml.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <thread>

#include "health_watch.hpp"
#include "ilm/dds/team.hpp"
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

/// Ground truth of every robot by stamp [ms].
class Truth {
 public:
  explicit Truth(dds::Participant& participant)
      : reader_(participant, "sim/ground_truth",
                [this](const msg::GroundTruth& g, const dds::fdds::SampleInfo&) {
                  std::lock_guard<std::mutex> lock(mutex_);
                  by_robot_[g.robot_id().to_string()][test::stamp_ms(g.stamp())] = dds::from_msg(g.pose());
                }) {}
  std::optional<Pose2> at(const std::string& robot, double stamp) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto r = by_robot_.find(robot);
    if (r == by_robot_.end()) return std::nullopt;
    const auto it = r->second.find(std::llround(stamp * 1000.0));
    if (it == r->second.end()) return std::nullopt;
    return it->second;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::map<std::int64_t, Pose2>> by_robot_;
  dds::Reader<msg::GroundTruth, msg::GroundTruthPubSubType> reader_;  // last: destroyed first
};

std::set<std::string> ids_of(const std::vector<Teammate>& mates) {
  std::set<std::string> ids;
  for (const Teammate& m : mates) ids.insert(m.sample.robot_id);
  return ids;
}

bool all_localized(const std::vector<Teammate>& mates) {
  return std::all_of(mates.begin(), mates.end(), [](const Teammate& m) { return m.sample.localized; });
}

TEST(TeamSharing, TopicQosIsBestEffortKeepLastOneWithALifespan) {
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_team_sharing_qos");
  dds::fdds::DataWriterQos writer;
  dds::fdds::DataReaderQos reader;
  ASSERT_EQ(participant.publisher()->get_datawriter_qos_from_profile(dds::kTeamPoseTopic, writer),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  ASSERT_EQ(participant.subscriber()->get_datareader_qos_from_profile(dds::kTeamPoseTopic, reader),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(writer.reliability().kind, dds::fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(reader.reliability().kind, dds::fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(writer.durability().kind, dds::fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(reader.durability().kind, dds::fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(writer.history().kind, dds::fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(writer.history().depth, 1);
  EXPECT_EQ(reader.history().depth, 1);
  EXPECT_EQ(writer.lifespan().duration.seconds, 0);
  EXPECT_EQ(writer.lifespan().duration.nanosec, 500000000u);
  EXPECT_EQ(reader.lifespan().duration.nanosec, 500000000u);
  EXPECT_GE(reader.resource_limits().max_instances, 32);  // Fast DDS's default is 10
}

TEST(TeamSharing, TeammatesAreFreshAndAccurateAKilledRobotDropsOutAndAnotherTeamIsNeverSeen) {
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_team_sharing");
  Truth truth(participant);
  // Each robot's view, and the bench's (no own robot: all three).
  std::map<std::string, std::unique_ptr<dds::TeammatePoses>> views;
  for (const std::string& robot : kRobots)
    views[robot] = std::make_unique<dds::TeammatePoses>(participant, "team1", robot);
  // Another team on the same domain: its writer claims to be a team1 robot in the team1 field, but
  // writes in its own partition. Its own reader is the control that the samples do flow.
  dds::TeamPosePublisher intruder(participant, "other", "robot9");
  dds::TeammatePoses other_team(participant, "other", "");
  std::atomic<bool> stop_intruder{false};
  std::thread intruder_thread([&] {
    while (!stop_intruder) {
      TeammateSample s;
      s.robot_id = "robot9";
      s.team = "team1";
      s.stamp = dds::now_seconds();
      s.pose = {0.0, 0.0, 0.0};
      s.quality = 1.0;
      s.localized = true;
      intruder.write(dds::to_msg(s));
      std::this_thread::sleep_for(50ms);  // the intruder's rate: 20 Hz
    }
  });
  struct StopIntruder {
    std::atomic<bool>& stop;
    std::thread& thread;
    ~StopIntruder() {
      stop = true;
      thread.join();
    }
  } stop_guard{stop_intruder, intruder_thread};

  std::map<std::string, std::vector<std::unique_ptr<ChildProcess>>> robots;
  const test::HealthWatch health(participant);
  std::vector<std::string> consumers;
  for (const char* service : {"ilm-fusion", "ilm-solver", "ilm-perception"})
    for (const std::string& robot : kRobots) {
      robots[robot].push_back(std::make_unique<ChildProcess>(robot_command(service, robot)));
      consumers.push_back(std::string(service) + "-" + robot);  // its --process-name
    }
  // The consumers up before the first frame.
  ASSERT_TRUE(health.wait_for(consumers, 15s)) << "the robots' consumers did not start";
  for (const std::string& robot : kRobots)
    robots[robot].push_back(std::make_unique<ChildProcess>(robot_command("ilm-sim", robot)));

  // Every robot holds both teammates, localized.
  const auto everyone_localized = [&] {
    for (const std::string& robot : kRobots) {
      const std::vector<Teammate> mates = views[robot]->latest();
      if (mates.size() != 2 || !all_localized(mates)) return false;
    }
    return true;
  };
  ASSERT_TRUE(test::wait_until(everyone_localized, 30s)) << "the robots never all shared a localized pose";

  // Several moments over 5 s: every teammate held, at most 0.3 s old, near its ground truth.
  double max_age = 0.0, sum_sq = 0.0, max_error = 0.0;
  int compared = 0, moments = 0;
  std::map<std::string, double> max_apart;  // per pair of robots: tracks differ
  for (; moments < 50; ++moments) {
    const double now = dds::now_seconds();
    for (const std::string& robot : kRobots) {
      const std::vector<Teammate> mates = views[robot]->latest(now);
      std::set<std::string> expected(kRobots.begin(), kRobots.end());
      expected.erase(robot);
      ASSERT_EQ(ids_of(mates), expected) << robot << "'s view at moment " << moments;
      for (const Teammate& m : mates) {
        max_age = std::max(max_age, m.age);
        EXPECT_LE(m.age, 0.3) << robot << " holds " << m.sample.robot_id << " at moment " << moments;
        EXPECT_TRUE(m.sample.localized);
        EXPECT_EQ(m.sample.active_solver, "ilm");
        EXPECT_EQ(m.sample.team, "team1");
        EXPECT_GT(m.sample.quality, 0.0);
        EXPECT_LE(m.sample.quality, 1.0);
        if (const std::optional<Pose2> t = truth.at(m.sample.robot_id, m.sample.stamp)) {
          const double e = position_distance(*t, m.sample.pose);
          sum_sq += e * e;
          max_error = std::max(max_error, e);
          ++compared;
        }
      }
      if (robot == "robot1" && mates.size() == 2)
        max_apart["robot2-robot3"] = std::max(max_apart["robot2-robot3"],
                                              position_distance(mates[0].sample.pose, mates[1].sample.pose));
    }
    std::this_thread::sleep_for(100ms);  // the subject: 50 moments 0.1 s apart
  }
  const double rmse = compared ? std::sqrt(sum_sq / compared) : NAN;
  std::printf(
      "teammate poses: %d moments, max age %.3f s, %d compared with ground truth: RMSE %.3f m, max %.3f m\n",
      moments, max_age, compared, rmse, max_error);
  EXPECT_GT(compared, 150);  // 50 moments x 6 teammate poses, most with a truth sample at their stamp
  EXPECT_LT(rmse, 0.3);
  EXPECT_LT(max_error, 1.0);
  EXPECT_GT(max_apart["robot2-robot3"], 1.0) << "robot2 and robot3 walk the same track";

  // robot3's fusion dies: it vanishes from robot1's and robot2's views after the lifespan.
  robots["robot3"][0]->signal(SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  const auto robot3_gone = [&] {
    for (const char* robot : {"robot1", "robot2"})
      if (ids_of(views[robot]->latest()).count("robot3")) return false;
    return true;
  };
  ASSERT_TRUE(test::wait_until(robot3_gone, 3s)) << "robot3 still held 3 s after its fusion was killed";
  const double drop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  std::printf("robot3 dropped out of its teammates' views %.3f s after SIGKILL of its fusion\n", drop_s);
  EXPECT_GT(drop_s, 0.3);              // held until its last sample was max_age old, not dropped at once
  EXPECT_LT(drop_s, 0.5 + 0.1 + 0.3);  // lifespan + one publication period + margin
  // The others are still held by everyone, robot3's own view included (its other processes live).
  EXPECT_EQ(ids_of(views["robot1"]->latest()), (std::set<std::string>{"robot2"}));
  EXPECT_EQ(ids_of(views["robot3"]->latest()), (std::set<std::string>{"robot1", "robot2"}));

  // The other team's samples flowed all along, but never into team1's partition.
  EXPECT_GT(other_team.counts().received, 100u) << "the other team's writer sent nothing: no control";
  for (const auto& [robot, view] : views) {
    const dds::TeammatePoses::Counts c = view->counts();
    EXPECT_EQ(c.other_team, 0u) << robot;
    EXPECT_EQ(c.malformed, 0u) << robot;
    EXPECT_GT(c.taken, 100u) << robot;
    EXPECT_EQ(ids_of(view->latest()).count("robot9"), 0u) << robot;
  }
}

// The deployment file: three robots and the monitor through ilm-launch. Every process's health
// reaches the monitor (13 keyed instances: above Fast DDS's default of 10 per reader), and a
// bench reader of team1 holds all three robots.
TEST(TeamSharing, SimTeamDeploymentRunsThreeRobotsThatShareTheirPoses) {
  constexpr int kLaunchDomain = test::domain(1);
  const TempDir dir;
  dds::Participant participant(kLaunchDomain, dds::default_profiles_path(), "test_team_sharing_launch");
  dds::TeammatePoses bench(participant, "team1", "");
  test::ChildProcess launcher({test::tool_binary("ilm-launch"),
                               test::source_path("config/deploy/sim_team.yaml"), "--duration", "14",
                               "--domain", std::to_string(kLaunchDomain), "--out", dir.path("run")});
  std::set<std::string> seen_localized;
  double max_age = 0.0;
  const auto end = std::chrono::steady_clock::now() + 13s;
  while (std::chrono::steady_clock::now() < end) {
    for (const Teammate& m : bench.latest()) {
      if (!m.sample.localized) continue;
      seen_localized.insert(m.sample.robot_id);
      max_age = std::max(max_age, m.age);
    }
    std::this_thread::sleep_for(100ms);  // the subject: the bench's view every 0.1 s of the 13 s run
  }
  const auto status = launcher.wait_for_exit(30s);
  ASSERT_TRUE(status.has_value()) << "ilm-launch did not end after its 14 s";
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << "a process of the deployment died";
  EXPECT_EQ(seen_localized, (std::set<std::string>{"robot1", "robot2", "robot3"}));
  EXPECT_LE(max_age, 0.5);

  std::ifstream file(dir.path("run") + "/report.json");
  ASSERT_TRUE(file) << "no report.json";
  const nlohmann::json report = nlohmann::json::parse(file);
  for (const char* service : {"ilm-sim", "ilm-perception", "ilm-solver", "ilm-fusion"})
    for (const std::string& robot : kRobots)
      EXPECT_TRUE(report["processes"].contains(std::string(service) + "-" + robot))
          << service << "-" << robot << " never reached the monitor's health view";
  EXPECT_LT(report["position_rmse_m"].get<double>(), 0.25);  // robot1, the monitored one
  std::printf("sim_team.yaml: bench max teammate age %.3f s, robot1 RMSE %.3f m, %zu processes in health\n",
              max_age, report["position_rmse_m"].get<double>(), report["processes"].size());
}

}  // namespace
}  // namespace ilm
