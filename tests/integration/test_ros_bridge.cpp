// ilm-ros-bridge against a ROS 2 node's side of the wire: ilm-ros-cyclone-peer (Eclipse Cyclone DDS,
// the ROS types from idl/ros's .msg files through Cyclone's idlc, no Fast DDS and none of the
// bridge's code) with the endpoints a ROS 2 node on rmw_cyclonedds_cpp makes: topics rt/..., types
// pkg::msg::dds_::Name_, no key, SHARED ownership, the default partition, ROS's QoS. Real processes
// over loopback DDS, each test on its own domain (tests/domains.txt).
//   - ilm-launch config/deploy/sim_ros.yaml localizes as sim.yaml does, and every localized fused
//     state reaches the ROS reader on /ilm/pose with its stamp, pose and covariance in ROS's layout;
//   - a ROS /robot1/initialpose moves the fused pose (set pose reaches fusion; the bridge in the
//     namespace robot1);
//   - ROS /vision/markings, /vision/goalposts and /odom alone localize the pipeline, malformed ROS
//     samples among them are dropped and counted in the bridge's health, and /tf's map -> odom
//     composed with the odometry's pose is the fused pose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "ilm/config/field_config.hpp"
#include "ilm/core/evaluation/accuracy.hpp"
#include "pipeline_processes.hpp"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;
using Json = nlohmann::json;
using test::ChildProcess;

/// The Cyclone peer with its output in `out_path`.
std::unique_ptr<ChildProcess> start_peer(int domain, const std::string& out_path, const std::string& args) {
  return std::make_unique<ChildProcess>(
      std::vector<std::string>{"/bin/sh", "-c",
                               "exec " + test::tool_binary("ilm-ros-cyclone-peer") + " --domain " +
                                   std::to_string(domain) + " " + args + " > " + out_path});
}

std::vector<Json> read_lines(const std::string& path) {
  std::vector<Json> lines;
  std::ifstream in(path);
  for (std::string text; std::getline(in, text);)
    if (!text.empty()) lines.push_back(Json::parse(text));
  return lines;
}

double yaw_of(const Json& q) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  return std::atan2(2.0 * (w * z + x * y), w * w + x * x - y * y - z * z);
}

/// Every fused state by stamp [ns] (fusion publishes at an odometry sample and again at the same
/// stamp when it applies an estimate), the ground truth by stamp [ms], and the bridge's health.
class Observer {
 public:
  explicit Observer(dds::Participant& participant)
      : truth_(participant, "sim/ground_truth",
               [this](const msg::GroundTruth& g, const dds::fdds::SampleInfo&) {
                 std::lock_guard<std::mutex> lock(mutex_);
                 truth_by_ms_[test::stamp_ms(g.stamp())] = dds::from_msg(g.pose());
                 last_truth_ = dds::from_msg(g.pose());
               }),
        health_(participant, "health",
                [this](const msg::Health& h, const dds::fdds::SampleInfo&) {
                  if (h.process() != "ilm-ros-bridge") return;
                  std::lock_guard<std::mutex> lock(mutex_);
                  bridge_detail_ = h.detail().to_string();
                  bridge_dropped_ = h.dropped();
                }),
        fused_(
            participant, "fused_state",
            [this](const msg::FusedState& f, const dds::fdds::SampleInfo&) {
              std::lock_guard<std::mutex> lock(mutex_);
              fused_by_ns_.emplace(dds::ns_of(f.stamp()), f);
              last_fused_ = f;
              last_arrival_ = dds::now_seconds();
              fused_log_.push_back({dds::now_seconds(), dds::from_msg(f.pose()), f.localized()});
            },
            dds::keeping(test::kEveryFusedState)) {}

  struct Fused {
    double arrival;
    Pose2 pose;
    bool localized;
  };

  std::vector<msg::FusedState> fused_at(std::int64_t ns) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<msg::FusedState> out;
    const auto range = fused_by_ns_.equal_range(ns);
    for (auto it = range.first; it != range.second; ++it) out.push_back(it->second);
    return out;
  }
  /// Localized fused states stamped in [from_ns, to_ns].
  std::size_t localized_between(std::int64_t from_ns, std::int64_t to_ns) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t n = 0;
    for (auto it = fused_by_ns_.lower_bound(from_ns); it != fused_by_ns_.end() && it->first <= to_ns; ++it)
      n += it->second.localized() ? 1 : 0;
    return n;
  }
  AccuracyStats accuracy() const {
    std::lock_guard<std::mutex> lock(mutex_);
    AccuracyStats error;
    for (const auto& [ns, f] : fused_by_ns_) {
      if (!f.localized()) continue;
      const auto it = truth_by_ms_.find(test::stamp_ms(f.stamp()));
      if (it != truth_by_ms_.end()) error.add(dds::from_msg(f.pose()), it->second);
    }
    return error;
  }
  std::optional<msg::FusedState> last_fused() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_fused_;
  }
  bool localized_and_sharp() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_fused_ && last_fused_->localized() && last_fused_->covariance()[0] < 0.25;
  }
  std::vector<Fused> fused_since(double t) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Fused> out;
    for (const Fused& f : fused_log_)
      if (f.arrival >= t) out.push_back(f);
    return out;
  }
  Pose2 truth() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_truth_;
  }
  std::string bridge_detail() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return bridge_detail_;
  }
  unsigned long long bridge_dropped() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return bridge_dropped_;
  }

 private:
  mutable std::mutex mutex_;
  std::multimap<std::int64_t, msg::FusedState> fused_by_ns_;
  std::vector<Fused> fused_log_;
  std::map<std::int64_t, Pose2> truth_by_ms_;
  Pose2 last_truth_;
  std::optional<msg::FusedState> last_fused_;
  double last_arrival_ = 0.0;
  std::string bridge_detail_;
  unsigned long long bridge_dropped_ = 0;
  dds::Reader<msg::GroundTruth, msg::GroundTruthPubSubType> truth_;
  dds::Reader<msg::Health, msg::HealthPubSubType> health_;
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused_;
};

/// The matched-writer line of the peer for `topic`.
std::optional<Json> matched_line(const std::vector<Json>& lines, const std::string& topic) {
  for (const Json& line : lines)
    if (line.value("matched", "") == topic) return line;
  return std::nullopt;
}

void expect_ros_endpoint(const std::vector<Json>& lines, const std::string& topic,
                         const std::string& dds_topic, const std::string& type_name) {
  const std::optional<Json> matched = matched_line(lines, topic);
  ASSERT_TRUE(matched) << "the ROS reader of " << topic << " (ROS QoS) matched no bridge writer";
  EXPECT_EQ(matched->at("topic_name"), dds_topic);
  EXPECT_EQ(matched->at("type_name"), type_name);
  EXPECT_EQ(matched->at("keyed"), false) << topic << ": a ROS type has no key";
  EXPECT_EQ(matched->at("ownership"), "shared") << topic;
  EXPECT_EQ(matched->at("partitions"), Json::array()) << topic << ": ROS endpoints use the default partition";
}

TEST(RosBridge, SimRosLocalizesAndEveryLocalizedFusedStateArrivesOnIlmPose) {
  constexpr int kDomain = test::domain(0);
  const TempDir dir;
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_ros_bridge");
  Observer observer(participant);
  test::ChildProcess launcher({test::tool_binary("ilm-launch"),
                               test::source_path("config/deploy/sim_ros.yaml"), "--duration", "22",
                               "--domain", std::to_string(kDomain), "--out", dir.path("run")});
  // The ROS side from the middle of the run, once the pipeline has localized.
  ASSERT_TRUE(test::wait_until([&] { return observer.localized_and_sharp(); }, 15s)) << "never localized";
  const std::string peer_out = dir.path("peer.jsonl");
  {
    auto peer = start_peer(kDomain, peer_out, "--echo ilm/pose,ilm/status --duration 8");
    ASSERT_TRUE(peer->wait_for_exit(20s).has_value()) << "the peer did not end after its 8 s";
  }
  const auto status = launcher.wait_for_exit(40s);
  ASSERT_TRUE(status.has_value()) << "ilm-launch did not end after its 22 s";
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << "a process of sim_ros.yaml died";

  // Localized as sim.yaml does (test_pipeline's bounds).
  const AccuracyStats error = observer.accuracy();
  ASSERT_GT(error.count(), 500);
  EXPECT_LT(error.position_rmse(), 0.25);
  EXPECT_LT(error.heading_rmse() * 180.0 / M_PI, 5.0);

  const std::vector<Json> lines = read_lines(peer_out);
  expect_ros_endpoint(lines, "ilm/pose", "rt/ilm/pose",
                      "geometry_msgs::msg::dds_::PoseWithCovarianceStamped_");
  expect_ros_endpoint(lines, "ilm/status", "rt/ilm/status", "diagnostic_msgs::msg::dds_::DiagnosticArray_");

  // Every /ilm/pose sample is a localized fused state of the same stamp, field for field.
  std::size_t poses = 0, statuses = 0;
  std::int64_t first_ns = std::numeric_limits<std::int64_t>::max(), last_ns = 0;
  std::optional<Json> last_status;
  for (const Json& line : lines) {
    if (line.value("topic", "") == "ilm/status") {
      ++statuses;
      last_status = line;
      continue;
    }
    if (line.value("topic", "") != "ilm/pose") continue;
    ++poses;
    const std::int64_t ns = line.at("stamp_ns");
    first_ns = std::min(first_ns, ns);
    last_ns = std::max(last_ns, ns);
    const std::vector<msg::FusedState> same_stamp = observer.fused_at(ns);
    ASSERT_FALSE(same_stamp.empty()) << "an /ilm/pose stamped " << ns << " that no fused state has";
    ASSERT_EQ(line.at("frame_id"), "map");
    const std::vector<double> cov = line.at("covariance");
    ASSERT_EQ(cov.size(), 36u);
    bool equal = false;
    for (const msg::FusedState& f : same_stamp) {
      const auto& c = f.covariance();  // row-major 3 x 3 of (x, y, theta)
      equal = equal ||
              (f.localized() && line["position"][0] == f.pose().x() && line["position"][1] == f.pose().y() &&
               line["position"][2] == 0.0 &&
               std::abs(std::remainder(yaw_of(line["orientation"]) - f.pose().theta(), 2 * M_PI)) < 1e-9 &&
               cov[0] == c[0] && cov[1] == c[1] && cov[6] == c[3] && cov[7] == c[4] && cov[5] == c[2] &&
               cov[30] == c[6] && cov[11] == c[5] && cov[31] == c[7] && cov[35] == c[8] && cov[14] >= 1e3 &&
               cov[21] >= 1e3 && cov[28] >= 1e3 && cov[2] == 0.0 && cov[15] == 0.0);
    }
    ASSERT_TRUE(equal) << "/ilm/pose " << line.dump() << " is none of the fused states of its stamp";
  }
  // At the fused rate: every localized fused state of the window (reliable on both sides).
  ASSERT_GT(poses, 300u) << "/ilm/pose did not flow";
  const std::size_t fused = observer.localized_between(first_ns, last_ns);
  const double seconds = static_cast<double>(last_ns - first_ns) * 1e-9;
  std::printf(
      "/ilm/pose: %zu samples in %.2f s (%.1f Hz) for %zu localized fused states; position RMSE %.3f m\n",
      poses, seconds, static_cast<double>(poses) / seconds, fused, error.position_rmse());
  EXPECT_GE(static_cast<double>(poses), 0.98 * static_cast<double>(fused));
  // /ilm/status once a second, saying what the fused state says.
  EXPECT_GE(statuses, 6u);
  ASSERT_TRUE(last_status);
  const Json& entry = last_status->at("status").at(0);
  EXPECT_EQ(entry.at("hardware_id"), "robot1");
  EXPECT_EQ(entry.at("level"), 0);
  EXPECT_EQ(entry.at("values").at("localized"), "true");
  EXPECT_EQ(entry.at("values").at("active_solver"), "ilm");
  EXPECT_GT(std::stod(entry.at("values").at("quality").get<std::string>()), 0.0);

  // The monitor's run.mcap records the ROS view as it was on the wire: /ilm/status as the bridge
  // published it, decoded by Foxglove's .msg parser and ROS 2 CDR reader from the file's schema.
  const std::string decoded = dir.path("decoded.json");
  const std::string check = "node " + test::source_path("tools/mcap-check/check_mcap.mjs") + " " +
                            dir.path("run/run.mcap") + " --decode > " + decoded + " 2>&1";
  ASSERT_EQ(std::system(check.c_str()), 0) << check;
  std::ifstream decoded_file(decoded);
  const Json seen = Json::parse(decoded_file);
  bool status_channel = false;
  for (const Json& c : seen["indexed"]["channels"])
    if (c["topic"] == "/ilm/status") {
      status_channel = true;
      EXPECT_EQ(c["schemaEncoding"], "ros2msg");
      EXPECT_EQ(c["schema"], "diagnostic_msgs/msg/DiagnosticArray");
    }
  EXPECT_TRUE(status_channel) << "no /ilm/status channel in run.mcap";
  std::size_t recorded_statuses = 0;
  for (const Json& m : seen["indexed"]["decoded"]) {
    if (m["topic"] != "/ilm/status") continue;
    ++recorded_statuses;
    EXPECT_EQ(m["value"]["status"][0]["hardware_id"], "robot1");
  }
  // Once a second over the ~20 s the bridge ran.
  EXPECT_GE(recorded_statuses, 12u);
}

TEST(RosBridge, InitialPoseFromRosMovesTheFusedPose) {
  constexpr int kDomain = test::domain(1);
  const TempDir dir;
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_ros_bridge");
  Observer observer(participant);
  std::vector<std::unique_ptr<ChildProcess>> processes;
  // A robot of a team: the bridge in the namespace robot1, the ROS side publishing there.
  for (const std::string& name : test::deployment_processes("sim_ros", {"ilm-monitor"})) {
    std::vector<std::string> argv = test::for_test(test::deployment_command("sim_ros", name, kDomain), name,
                                                   dir.path("fusion_state.json"));
    const auto ns = std::find(argv.begin(), argv.end(), "--namespace");
    if (ns != argv.end() && ns + 1 != argv.end()) *(ns + 1) = "robot1";
    processes.push_back(std::make_unique<ChildProcess>(argv));
  }
  ASSERT_TRUE(test::wait_until([&] { return observer.localized_and_sharp(); }, 15s)) << "never localized";
  std::this_thread::sleep_for(1s);  // tracking, not the first fix

  // rviz's "2D Pose Estimate" 1.5 m from where the robot is.
  const Pose2 truth = observer.truth();
  const Pose2 commanded{truth.x + 1.5, truth.y, truth.theta};
  const std::string script = dir.path("initialpose.jsonl");
  std::ofstream(script) << Json{{"topic", "initialpose"},
                                {"at", 0.0},
                                {"x", commanded.x},
                                {"y", commanded.y},
                                {"yaw", commanded.theta}}
                               .dump()
                        << "\n";
  const double sent_at = dds::now_seconds();
  auto peer = start_peer(kDomain, dir.path("peer.jsonl"),
                         "--namespace /robot1 --script " + script + " --duration 1.5");
  double closest = 1e9;
  const auto near_commanded = [&] {
    for (const auto& f : observer.fused_since(sent_at))
      closest = std::min(closest, std::hypot(f.pose.x - commanded.x, f.pose.y - commanded.y));
    return closest < 0.4;
  };
  // The peer's discovery of the bridge's reader (under a second on loopback) plus the command's way.
  EXPECT_TRUE(test::wait_until(near_commanded, 3s)) << "the fused state did not follow /initialpose: closest "
                                                    << closest << " m; bridge: " << observer.bridge_detail();
  ASSERT_TRUE(peer->wait_for_exit(10s).has_value());
  const std::vector<Json> lines = read_lines(dir.path("peer.jsonl"));
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front().value("writer_matched", ""), "initialpose");
  EXPECT_EQ(lines.front().value("readers", 0), 1)
      << "the ROS writer (ROS default QoS) matched no bridge reader";
  EXPECT_TRUE(test::wait_until(
      [&] { return observer.bridge_detail().find("initialpose=1/1") != std::string::npos; }, 3s))
      << observer.bridge_detail();
  std::printf("/initialpose: the fused state came within %.2f m of the commanded pose\n", closest);
}

/// The field's landmarks seen from `pose` within `range` [m], in the body frame: the marking
/// intersections (L, T, X as 2, 3, 4 rays) and goal posts a ROS vision would report.
struct View {
  Json intersections = Json::array();
  Json posts = Json::array();
};
View view_from(const FieldMap& field, const Pose2& pose, double range) {
  View view;
  for (const Landmark& l : field.landmarks()) {
    const Eigen::Vector2d p = pose.inverse_transform(l.p_world);
    if (p.norm() > range) continue;
    if (l.type == LandmarkType::GoalPost) {
      view.posts.push_back({{"x", p.x()}, {"y", p.y()}, {"confidence", 0.9}});
      continue;
    }
    const int rays = l.type == LandmarkType::L ? 2 : l.type == LandmarkType::T ? 3 : 4;
    view.intersections.push_back({{"x", p.x()}, {"y", p.y()}, {"rays", rays}, {"confidence", -1.0}});
  }
  return view;
}

TEST(RosBridge, RosMarkingsGoalpostsAndOdometryAloneLocalizeThePipeline) {
  constexpr int kDomain = test::domain(2);
  const TempDir dir;
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_ros_bridge");
  Observer observer(participant);
  // sim_ros.yaml without the simulator (and the monitor): every input comes from the ROS side.
  std::vector<std::unique_ptr<ChildProcess>> processes;
  // The bridge with an odometry frame: /tf map -> odom too.
  for (const std::string& name : test::deployment_processes("sim_ros", {"ilm-monitor", "ilm-sim"})) {
    std::vector<std::string> argv = test::for_test(test::deployment_command("sim_ros", name, kDomain), name,
                                                   dir.path("fusion_state.json"));
    if (name == "ilm-ros-bridge") argv.insert(argv.end(), {"--odom-frame", "odom"});
    processes.push_back(std::make_unique<ChildProcess>(argv));
  }

  // A robot standing still at `truth`: odometry at 50 Hz, its vision at 10 Hz for 8 s, and among
  // them malformed samples a buggy vision could send.
  const FieldMap field = load_field_map(test::source_path("config/field/adult_size.yaml"));
  const Pose2 truth{-2.0, 1.0, 0.3};
  const View view = view_from(field, truth, 6.0);
  const Pose2 odom_pose{0.5, -0.2, 0.4};
  ASSERT_GE(view.intersections.size(), 4u);
  const std::string script = dir.path("vision.jsonl");
  {
    std::ofstream out(script);
    // Standing still where the odometry's frame put it: odom_pose in `odom`.
    out << Json{{"topic", "odom"},  {"at", 0.0},        {"every", 0.02},         {"until", 8.0},
                {"x", odom_pose.x}, {"y", odom_pose.y}, {"yaw", odom_pose.theta}}
               .dump()
        << "\n";
    out << Json{{"topic", "vision/markings"},
                {"at", 0.05},
                {"every", 0.1},
                {"until", 8.0},
                {"intersections", view.intersections}}
               .dump()
        << "\n";
    out << Json{{"topic", "vision/goalposts"},
                {"at", 0.07},
                {"every", 0.5},
                {"until", 8.0},
                {"posts", view.posts}}
               .dump()
        << "\n";
    const Json bad = Json::array({{{"x", 1.0}, {"y", 0.0}, {"rays", 7}},
                                  {{"x", 1e7}, {"y", 0.0}, {"rays", 2}},
                                  {{"x", 1.0}, {"y", 0.0}, {"rays", 3}, {"confidence", 2.5}}});
    out << Json{{"topic", "vision/markings"},
                {"at", 1.0},
                {"every", 1.0},
                {"until", 6.0},
                {"intersections", bad}}
               .dump()
        << "\n";
    out << Json{{"topic", "vision/markings"},
                {"at", 1.5},
                {"every", 1.0},
                {"until", 6.0},
                {"frame_id", "camera_optical_frame"},
                {"intersections", view.intersections}}
               .dump()
        << "\n";
    out << Json{{"topic", "odom"}, {"at", 2.01}, {"v_forward", 40.0}}.dump() << "\n";
  }
  auto peer = start_peer(kDomain, dir.path("peer.jsonl"), "--script " + script + " --echo tf --duration 9");
  ASSERT_TRUE(peer->wait_for_exit(25s).has_value()) << "the peer did not end";

  const std::vector<Json> lines = read_lines(dir.path("peer.jsonl"));
  for (const char* topic : {"odom", "vision/markings", "vision/goalposts"}) {
    bool matched = false;
    for (const Json& line : lines)
      matched = matched || (line.value("writer_matched", "") == topic && line.value("readers", 0) == 1);
    EXPECT_TRUE(matched) << "the ROS writer of " << topic << " (sensor-data QoS) matched no bridge reader";
  }
  const std::optional<msg::FusedState> last = observer.last_fused();
  ASSERT_TRUE(last) << "no fused state: the ROS odometry did not reach fusion; bridge: "
                    << observer.bridge_detail();
  ASSERT_TRUE(last->localized()) << "not localized from the ROS markings; bridge: "
                                 << observer.bridge_detail();
  // The field is point-symmetric: a view cannot tell the pose from its mirror through the centre.
  const Pose2 fused = dds::from_msg(last->pose());
  const Pose2 mirror = mirrored_through_centre(truth);
  const double error = std::min(position_distance(fused, truth), position_distance(fused, mirror));
  const double heading = std::min(heading_distance(fused, truth), heading_distance(fused, mirror));
  EXPECT_LT(error, 0.15) << "fused (" << fused.x << ", " << fused.y << ", " << fused.theta << ")";
  EXPECT_LT(heading, 0.05);
  // The malformed samples were dropped and counted by reason: per item, 5 samples of each bad kind,
  // sent best effort (a lost one would leave 4: loopback loses one now and then).
  ASSERT_TRUE(test::wait_until(
      [&] { return observer.bridge_detail().find("wrong_frame") != std::string::npos; }, 3s));
  const std::string detail = observer.bridge_detail();
  const auto count_of = [&](const std::string& reason) -> std::size_t {
    const std::size_t at = detail.find(reason + "=");
    return at == std::string::npos ? 0 : std::stoul(detail.substr(at + reason.size() + 1));
  };
  const std::size_t seen = view.intersections.size();
  EXPECT_GE(count_of("unknown_rays"), 4u) << detail;
  EXPECT_LE(count_of("unknown_rays"), 5u) << detail;
  EXPECT_GE(count_of("bad_confidence"), 4u) << detail;
  EXPECT_LE(count_of("bad_confidence"), 5u) << detail;
  EXPECT_GE(count_of("out_of_range"), 4u) << detail;  // the 10^7 m items and the 40 m/s odometry
  EXPECT_LE(count_of("out_of_range"), 6u) << detail;
  EXPECT_GE(count_of("wrong_frame"), 4 * seen) << detail;
  EXPECT_LE(count_of("wrong_frame"), 5 * seen) << detail;
  EXPECT_EQ(count_of("non_finite"), 0u) << detail;
  EXPECT_GE(observer.bridge_dropped(), 12u + 4 * seen);
  // /tf: map -> odom such that map -> odom -> base_footprint is the fused pose of the same stamp.
  std::size_t transforms = 0, checked = 0;
  for (const Json& line : lines) {
    if (line.value("topic", "") != "tf") continue;
    ++transforms;
    const Json& t = line.at("transforms").at(0);
    EXPECT_EQ(t.at("frame_id"), "map");
    EXPECT_EQ(t.at("child_frame_id"), "odom");
    const Pose2 map_odom{t["translation"][0], t["translation"][1], yaw_of(t["rotation"])};
    const Pose2 through = map_odom.compose(odom_pose);
    bool found = false;
    for (const msg::FusedState& f : observer.fused_at(t.at("stamp_ns")))
      found = found || (position_distance(through, dds::from_msg(f.pose())) < 1e-9 &&
                        heading_distance(through, dds::from_msg(f.pose())) < 1e-9);
    checked += found ? 1 : 0;
  }
  EXPECT_GT(transforms, 100u) << "/tf did not flow";
  EXPECT_EQ(checked, transforms) << "map -> odom -> base_footprint is not the fused pose of its stamp";
  std::printf("ROS vision alone: fused %.3f m, %.3f rad from the truth (or its mirror); bridge: %s\n", error,
              heading, detail.c_str());
}

}  // namespace
}  // namespace ilm
