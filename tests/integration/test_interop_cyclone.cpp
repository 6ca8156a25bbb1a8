// Another DDS vendor reads the topics: ilm-cyclone-echo (Eclipse Cyclone DDS, its types generated
// from idl/ilm_msgs.idl by Cyclone's own IDL compiler, no Fast DDS linked) subscribes to the
// running pipeline over loopback, and every sample it prints must equal, field for field, the
// sample a Fast DDS reader of the same topic received with the same stamp.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "health_watch.hpp"
#include "pipeline_processes.hpp"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;
using test::ChildProcess;
using Json = nlohmann::json;

constexpr int kDomain = test::domain(0);
constexpr double kEchoSeconds = 3.0;

Json pose_json(const msg::Pose2D& p) {
  return {{"x", p.x()}, {"y", p.y()}, {"theta", p.theta()}};
}
Json covariance_json(const std::array<double, 9>& c) {
  return Json(std::vector<double>(c.begin(), c.end()));
}

/// Which sample of its topic this is: the stamp, and for fused_state the last applied frame too
/// (fusion publishes at each odometry sample and again, at the same stamp, when it applies an
/// estimate).
std::string identity(const Json& sample) {
  return std::to_string(sample.at("stamp_ns").get<std::int64_t>()) + "/" +
         std::to_string(sample.value("last_frame_id", 0ULL));
}

/// What Fast DDS readers of the four topics received, by identity(), in the echo's JSON shape
/// (so that one comparison covers every field the echo prints).
class FastDdsSide {
 public:
  explicit FastDdsSide(dds::Participant& participant)
      : fused_(participant, "fused_state",
               [this](const msg::FusedState& f, const dds::fdds::SampleInfo&) {
                 keep("fused_state", {{"robot_id", f.robot_id().to_string()},
                                      {"stamp_ns", dds::ns_of(f.stamp())},
                                      {"pose", pose_json(f.pose())},
                                      {"covariance", covariance_json(f.covariance())},
                                      {"localized", f.localized()},
                                      {"last_solver", f.last_solver().to_string()},
                                      {"last_frame_id", f.last_frame_id()}});
               }),
        estimates_(participant, "pose_estimate",
                   [this](const msg::PoseEstimate& e, const dds::fdds::SampleInfo&) {
                     keep("pose_estimate", {{"robot_id", e.robot_id().to_string()},
                                            {"stamp_ns", dds::ns_of(e.stamp())},
                                            {"solver", e.solver().to_string()},
                                            {"pose", pose_json(e.pose())},
                                            {"covariance", covariance_json(e.covariance())},
                                            {"status", static_cast<int>(e.status())},
                                            {"mean_error", e.mean_error()},
                                            {"inliers", e.inliers()},
                                            {"frame_id", e.frame_id()}});
                   }),
        landmarks_(participant, "landmarks",
                   [this](const msg::Landmarks& l, const dds::fdds::SampleInfo&) {
                     Json items = Json::array();
                     for (const msg::LandmarkDetection& d : l.items())
                       items.push_back({{"type", static_cast<int>(d.type())},
                                        {"x", d.x()},
                                        {"y", d.y()},
                                        {"confidence", d.confidence()}});
                     keep("landmarks", {{"robot_id", l.robot_id().to_string()},
                                        {"stamp_ns", dds::ns_of(l.stamp())},
                                        {"frame_id", l.frame_id()},
                                        {"items", items}});
                   }),
        odometry_(participant, "odometry", [this](const msg::Odometry& o, const dds::fdds::SampleInfo&) {
          keep("odometry", {{"robot_id", o.robot_id().to_string()},
                            {"stamp_ns", dds::ns_of(o.stamp())},
                            {"v_forward", o.v_forward()},
                            {"v_side", o.v_side()},
                            {"yaw_rate", o.yaw_rate()}});
        }) {}

  /// The sample of `topic` with identity `id`, null when this side never got one.
  Json at(const std::string& topic, const std::string& id) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto of_topic = samples_.find(topic);
    if (of_topic == samples_.end()) return nullptr;
    const auto it = of_topic->second.find(id);
    return it == of_topic->second.end() ? Json(nullptr) : it->second;
  }
  bool localized() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_localized_;
  }

 private:
  void keep(const std::string& topic, Json sample) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (topic == "fused_state") last_localized_ = sample.at("localized").get<bool>();
    const std::string id = identity(sample);  // before the move below
    samples_[topic][id] = std::move(sample);
  }

  mutable std::mutex mutex_;
  std::map<std::string, std::map<std::string, Json>> samples_;
  bool last_localized_ = false;
  // Readers last: destroyed first, so no callback runs into destroyed members.
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused_;
  dds::Reader<msg::PoseEstimate, msg::PoseEstimatePubSubType> estimates_;
  dds::Reader<msg::Landmarks, msg::LandmarksPubSubType> landmarks_;
  dds::Reader<msg::Odometry, msg::OdometryPubSubType> odometry_;
};

/// ilm-cyclone-echo on `topic` for kEchoSeconds, its JSON lines in `output`.
std::unique_ptr<ChildProcess> start_echo(const std::string& topic, const std::string& output) {
  return std::make_unique<ChildProcess>(std::vector<std::string>{
      "/bin/sh", "-c",
      "exec " + test::tool_binary("ilm-cyclone-echo") + " --topic " + topic + " --domain " +
          std::to_string(kDomain) + " --duration " + std::to_string(kEchoSeconds) + " > " + output});
}

std::vector<Json> read_lines(const std::string& path) {
  std::vector<Json> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) lines.push_back(Json::parse(line));
  return lines;
}

TEST(InteropCyclone, CycloneDdsReadsEveryTopicItSubscribesExactlyAsFastDdsDoes) {
  const TempDir dir;
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_interop_cyclone");
  FastDdsSide fast_dds(participant);
  const test::HealthWatch health(participant);
  // config/deploy/sim.yaml's consumers in its order (the monitor aside: the test reads every topic),
  // running before the simulator starts.
  const std::vector<std::string> consumers = test::deployment_processes("sim", {"ilm-monitor", "ilm-sim"});
  std::vector<std::unique_ptr<ChildProcess>> processes;
  for (const std::string& name : consumers)
    processes.push_back(std::make_unique<ChildProcess>(test::pipeline_command(name, kDomain)));
  ASSERT_TRUE(health.wait_for(consumers, 10s)) << "the consumers did not start";
  processes.push_back(std::make_unique<ChildProcess>(test::pipeline_command("ilm-sim", kDomain)));
  ASSERT_TRUE(test::wait_until([&] { return fast_dds.localized(); }, 10s)) << "the pipeline never localized";

  // Expected in kEchoSeconds, less the echo's start and discovery (about 0.5 s here).
  const std::map<std::string, std::size_t> at_least{
      {"fused_state", 150}, {"pose_estimate", 30}, {"odometry", 150}, {"landmarks", 30}};
  std::map<std::string, std::unique_ptr<ChildProcess>> echoes;
  for (const auto& [topic, count] : at_least) echoes[topic] = start_echo(topic, dir.path(topic + ".jsonl"));
  for (auto& [topic, echo] : echoes) {
    const auto status =
        echo->wait_for_exit(std::chrono::milliseconds(static_cast<int>(kEchoSeconds * 1000) + 5000));
    ASSERT_TRUE(status && WIFEXITED(*status) && WEXITSTATUS(*status) == 0)
        << "ilm-cyclone-echo --topic " << topic;
  }
  // The last samples reach the Fast DDS side too: wait for the last one echoed of each topic (a
  // keep-last-1 reader may miss one, which the counts below allow for, so no assertion here).
  const bool last_ones_seen = test::wait_until(
      [&] {
        for (const auto& [topic, count] : at_least) {
          const std::vector<Json> echoed = read_lines(dir.path(topic + ".jsonl"));
          if (!echoed.empty() && fast_dds.at(topic, identity(echoed.back())).is_null()) return false;
        }
        return true;
      },
      1s);
  if (!last_ones_seen) std::printf("the Fast DDS side missed the last sample of a topic\n");

  for (const auto& [topic, count] : at_least) {
    const std::vector<Json> echoed = read_lines(dir.path(topic + ".jsonl"));
    std::size_t same = 0, unseen = 0;
    for (const Json& sample : echoed) {
      const Json expected = fast_dds.at(topic, identity(sample));
      if (expected.is_null()) {
        ++unseen;  // a keep-last-1 reader may miss one while its callback runs
        continue;
      }
      EXPECT_EQ(sample, expected) << topic;
      same += sample == expected;
    }
    std::printf("%s: Cyclone DDS read %zu samples, %zu identical to Fast DDS's, %zu not seen there\n",
                topic.c_str(), echoed.size(), same, unseen);
    EXPECT_GE(echoed.size(), count) << topic;
    EXPECT_GE(same, echoed.size() * 95 / 100) << topic;
    ASSERT_FALSE(echoed.empty()) << topic;
    EXPECT_EQ(echoed.back().at("robot_id"), "robot1") << topic;
  }
}

}  // namespace
}  // namespace ilm
