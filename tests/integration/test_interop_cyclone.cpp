// Another DDS vendor reads the topics: ilm-cyclone-echo (Eclipse Cyclone DDS, its types generated
// from idl/ilm_msgs.idl by Cyclone's own IDL compiler, no Fast DDS linked) subscribes to the
// running pipeline over loopback, and every sample it prints must equal, field for field, the
// sample a Fast DDS reader of the same topic received with the same stamp. Once with the paper-noise
// pipeline (config/deploy/sim.yaml), and once from pixels (sim_camera.yaml), whose landmarks carry
// each point's covariance: Cyclone must read those too.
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
                                        {"confidence", d.confidence()},
                                        {"covariance",
                                         std::vector<double>(d.covariance().begin(), d.covariance().end())}});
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
std::unique_ptr<ChildProcess> start_echo(const std::string& topic, const std::string& output, int domain) {
  return std::make_unique<ChildProcess>(std::vector<std::string>{
      "/bin/sh", "-c",
      "exec " + test::tool_binary("ilm-cyclone-echo") + " --topic " + topic + " --domain " +
          std::to_string(domain) + " --duration " + std::to_string(kEchoSeconds) + " > " + output});
}

std::vector<Json> read_lines(const std::string& path) {
  std::vector<Json> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) lines.push_back(Json::parse(line));
  return lines;
}

/// Runs `deployment`'s pipeline on `domain` and ilm-cyclone-echo on each topic of `at_least` (the
/// samples expected in kEchoSeconds); every echoed sample must equal the Fast DDS reader's. Returns
/// the echoed samples by topic.
std::map<std::string, std::vector<Json>> echo_and_compare(
    const std::string& deployment, int domain, const std::map<std::string, std::size_t>& at_least) {
  std::map<std::string, std::vector<Json>> out;
  const TempDir dir;
  dds::Participant participant(domain, dds::default_profiles_path(), "test_interop_cyclone");
  FastDdsSide fast_dds(participant);
  const test::HealthWatch health(participant);
  // config/deploy/sim.yaml's consumers in its order (the monitor aside: the test reads every topic),
  // running before the simulator starts.
  const std::vector<std::string> consumers =
      test::deployment_processes(deployment, {"ilm-monitor", "ilm-sim"});
  const auto command = [&](const std::string& name) {
    return std::make_unique<ChildProcess>(
        test::for_test(test::deployment_command(deployment, name, domain), name, ""));
  };
  std::vector<std::unique_ptr<ChildProcess>> processes;
  for (const std::string& name : consumers) processes.push_back(command(name));
  if (!health.wait_for(consumers, 10s)) {
    ADD_FAILURE() << "the consumers did not start";
    return out;
  }
  processes.push_back(command("ilm-sim"));
  if (!test::wait_until([&] { return fast_dds.localized(); }, 10s)) {
    ADD_FAILURE() << "the pipeline never localized";
    return out;
  }

  std::map<std::string, std::unique_ptr<ChildProcess>> echoes;
  for (const auto& [topic, count] : at_least)
    echoes[topic] = start_echo(topic, dir.path(topic + ".jsonl"), domain);
  for (auto& [topic, echo] : echoes) {
    const auto status =
        echo->wait_for_exit(std::chrono::milliseconds(static_cast<int>(kEchoSeconds * 1000) + 5000));
    if (!(status && WIFEXITED(*status) && WEXITSTATUS(*status) == 0)) {
      ADD_FAILURE() << "ilm-cyclone-echo --topic " << topic;
      return out;
    }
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
    EXPECT_FALSE(echoed.empty()) << topic;
    if (!echoed.empty()) {
      EXPECT_EQ(echoed.back().at("robot_id"), "robot1") << topic;
    }
    out[topic] = echoed;
  }
  return out;
}

TEST(InteropCyclone, CycloneDdsReadsEveryTopicItSubscribesExactlyAsFastDdsDoes) {
  // Expected in kEchoSeconds, less the echo's start and discovery (about 0.5 s here).
  echo_and_compare("sim", test::domain(0),
                   {{"fused_state", 150}, {"pose_estimate", 30}, {"odometry", 150}, {"landmarks", 30}});
}

// From pixels, perception publishes each point's covariance: Cyclone reads the new field, the same
// to the bit as Fast DDS, and it is not zero.
TEST(InteropCyclone, CycloneDdsReadsTheLandmarksCovariances) {
  const auto echoed = echo_and_compare("sim_camera", test::domain(1), {{"landmarks", 30}});
  const auto it = echoed.find("landmarks");
  ASSERT_TRUE(it != echoed.end());
  std::size_t points = 0, with_covariance = 0;
  for (const Json& frame : it->second)
    for (const Json& item : frame.at("items")) {
      ++points;
      const std::vector<double> c = item.at("covariance").get<std::vector<double>>();
      ASSERT_EQ(c.size(), 4u);
      with_covariance += c[0] > 0.0 && c[3] > 0.0;
    }
  std::printf("landmarks from pixels: %zu points, %zu with a covariance\n", points, with_covariance);
  EXPECT_GT(points, 30u);
  EXPECT_EQ(with_covariance, points) << "every projected point carries its covariance";
}

}  // namespace
}  // namespace ilm
