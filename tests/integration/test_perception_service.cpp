// ilm-perception as a real process over loopback DDS: detections in the camera frame come out as
// body-frame landmarks with the configured camera pose applied, malformed and filtered detections
// are removed and counted per reason in `health`, out-of-order frames and other robots' frames never
// come out, SIGTERM stops it within 2 s, and a bad config file exits non-zero naming the file and
// the key. Camera frames (`camera_detections`) with known pixels come out as the ground points they
// show, with the covariance the camera model propagates; refused pixels are counted by reason,
// malformed frames and head-angle frames without a robot file are dropped and counted. Each test
// runs on its own DDS domain. (A recorded log through ilm-log-player and
// ilm-perception: test_log_player_service.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <mutex>
#include <sstream>

#include "child_process.hpp"
#include "ilm/camera/camera_frame.hpp"
#include "ilm/config/robot_config.hpp"
#include "ilm/dds/camera_convert.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;

/// "a=1 b=2" after the "; " of a health detail -> {a: 1, b: 2}.
std::map<std::string, unsigned long long> parse_detail(const std::string& detail) {
  std::map<std::string, unsigned long long> out;
  std::istringstream in(detail.substr(detail.find(';') + 1));
  std::string item;
  while (in >> item)
    if (const auto eq = item.find('='); eq != std::string::npos)
      out[item.substr(0, eq)] = std::stoull(item.substr(eq + 1));
  return out;
}

/// The test's side of the DDS conversation with one ilm-perception process.
class PerceptionHarness {
 public:
  PerceptionHarness(int domain, std::vector<std::string> extra_args)
      : participant_(domain, dds::default_profiles_path(), "test_perception_service"),
        detections_(participant_, "detections"),
        camera_(participant_, "camera_detections"),
        landmarks_(participant_, "landmarks",
                   [this](const msg::Landmarks& l, const dds::fdds::SampleInfo&) {
                     std::lock_guard<std::mutex> lock(mutex_);
                     landmarks_received_.push_back(l);
                   }),
        health_(participant_, "health", [this](const msg::Health& h, const dds::fdds::SampleInfo&) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (h.process() == "ilm-perception") last_health_ = h;
        }) {
    std::vector<std::string> argv = {test::service_binary("ilm-perception"), "--domain",
                                     std::to_string(domain)};
    argv.insert(argv.end(), extra_args.begin(), extra_args.end());
    process_.emplace(argv);
  }

  bool connected() {
    return test::wait_until([&] { return detections_.matched() > 0 && landmarks_.matched() > 0; }, 10s);
  }
  void send(const std::string& robot_id, unsigned long long frame_id, double t,
            const std::vector<msg::LandmarkDetection>& detections) {
    msg::Detections sample;
    sample.robot_id(robot_id);
    sample.frame_id(frame_id);
    sample.stamp(dds::to_stamp(t));
    sample.items(detections);
    detections_.write(sample);
    // A spacing between frames, not a wait for the answer (a malformed frame gets none): `landmarks`
    // keeps the last 1, so each frame must get through before the next.
    std::this_thread::sleep_for(30ms);
  }
  bool camera_connected() {
    return test::wait_until([&] { return camera_.matched() > 0 && landmarks_.matched() > 0; }, 10s);
  }
  void send_camera(const msg::CameraDetections& sample) {
    camera_.write(sample);
    std::this_thread::sleep_for(30ms);  // as send(): each frame through before the next
  }
  std::vector<msg::Landmarks> landmarks() {
    std::lock_guard<std::mutex> lock(mutex_);
    return landmarks_received_;
  }
  std::optional<msg::Health> health() {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_health_;
  }
  test::ChildProcess& process() { return *process_; }

 private:
  dds::Participant participant_;
  dds::Writer<msg::Detections, msg::DetectionsPubSubType> detections_;
  dds::Writer<msg::CameraDetections, msg::CameraDetectionsPubSubType> camera_;
  std::mutex mutex_;
  std::vector<msg::Landmarks> landmarks_received_;
  std::optional<msg::Health> last_health_;
  dds::Reader<msg::Landmarks, msg::LandmarksPubSubType> landmarks_;
  dds::Reader<msg::Health, msg::HealthPubSubType> health_;
  std::optional<test::ChildProcess> process_;  // last: stopped before the readers go
};

std::string detail_of(PerceptionHarness& h) {
  const auto health = h.health();
  return health ? std::string(health->detail().c_str()) : std::string("no health");
}

msg::LandmarkDetection detection(double x, double y, double confidence,
                                 msg::LandmarkType type = msg::LANDMARK_L) {
  msg::LandmarkDetection d;
  d.type(type);
  d.x(x);
  d.y(y);
  d.confidence(confidence);
  return d;
}

const char* kCameraConfig =
    "camera:\n  x: 0.1\n  y: 0.0\n  yaw: 0.2\nmin_confidence: 0.5\nmax_range: 6.0\nmax_age: 1.0\n";

// Two good detections, then one of each kind the adapter must remove.
std::vector<msg::LandmarkDetection> mixed_frame() {
  return {detection(2.0, 1.0, 0.9, msg::LANDMARK_T),
          detection(1.0, -1.0, 0.8),
          detection(1.0, 0.5, 0.2),                                       // low_confidence
          detection(7.0, 0.0, 0.9),                                       // out_of_range: 7.1 m from the body
          detection(std::nan(""), 0.0, 0.9),                              // non_finite
          detection(25.0, 1.0, 0.9),                                      // out_of_bounds
          detection(1.0, 1.0, std::nan("")),                              // bad_confidence
          detection(1.0, 1.0, 0.9, static_cast<msg::LandmarkType>(77))};  // unknown_type
}

void expect_transformed(const msg::LandmarkDetection& out, double x_cam, double y_cam) {
  const double c = std::cos(0.2), s = std::sin(0.2);  // kCameraConfig's pose
  EXPECT_NEAR(out.x(), c * x_cam - s * y_cam + 0.1, 1e-9);
  EXPECT_NEAR(out.y(), s * x_cam + c * y_cam, 1e-9);
}

TEST(PerceptionService, TransformsAndFiltersDetectionsAndStopsCleanly) {
  const TempDir dir;
  PerceptionHarness h(test::domain(0), {"--config", dir.write("camera.yaml", kCameraConfig)});
  ASSERT_TRUE(h.connected()) << "no DDS match with ilm-perception within 10 s";
  ASSERT_TRUE(test::wait_until(
      [&, k = 0ull]() mutable {
        ++k;
        h.send("robot1", k, 100.0 + 0.05 * static_cast<double>(k), mixed_frame());
        return !h.landmarks().empty();
      },
      5s));
  const unsigned long long first = h.landmarks().back().frame_id() + 1000;
  for (unsigned long long k = first; k < first + 20; ++k)
    h.send("robot1", k, 200.0 + 0.05 * static_cast<double>(k - first), mixed_frame());
  ASSERT_TRUE(test::wait_until([&] { return h.landmarks().back().frame_id() == first + 19; }, 3s));
  const auto frames = h.landmarks();
  EXPECT_GE(frames.size(), 15u) << "too many frames lost on loopback";
  for (const auto& f : frames) {
    EXPECT_EQ(f.robot_id(), "robot1");
    ASSERT_EQ(f.items().size(), 2u) << "frame " << f.frame_id() << ": a bad detection got through";
    EXPECT_EQ(f.items()[0].type(), msg::LANDMARK_T);
    expect_transformed(f.items()[0], 2.0, 1.0);
    expect_transformed(f.items()[1], 1.0, -1.0);
    if (f.frame_id() >= first) {
      EXPECT_NEAR(dds::to_seconds(f.stamp()), 200.0 + 0.05 * static_cast<double>(f.frame_id() - first), 1e-6);
    }
  }
  // Every frame the process published had one detection of each of the six drop reasons.
  ASSERT_TRUE(test::wait_until(
      [&] {
        const auto health = h.health();
        return health && health->published() >= frames.size() &&
               parse_detail(health->detail().c_str())["non_finite"] == health->published();
      },
      4s))
      << detail_of(h);
  const msg::Health health = *h.health();
  auto counts = parse_detail(health.detail().c_str());
  for (const char* reason :
       {"low_confidence", "out_of_range", "non_finite", "out_of_bounds", "bad_confidence", "unknown_type"})
    EXPECT_EQ(counts[reason], health.published()) << reason << " in '" << health.detail().c_str() << "'";
  EXPECT_EQ(health.dropped(), 6 * health.published());
  EXPECT_EQ(health.received(), health.published());

  h.process().signal(SIGTERM);
  ASSERT_EQ(test::exit_problem(h.process().wait_for_exit(2s)), "") << "ilm-perception";
}

TEST(PerceptionService, DropsOutOfOrderFramesAndIgnoresOtherRobots) {
  PerceptionHarness h(test::domain(1), {"--max-age", "1.0"});
  ASSERT_TRUE(h.connected());
  const std::vector<msg::LandmarkDetection> good = {detection(2.0, 1.0, 0.9)};
  ASSERT_TRUE(test::wait_until(
      [&] {
        h.send("robot1", 1, 10.0, good);
        return !h.landmarks().empty();
      },
      5s));
  h.send("robot1", 101, 11.0, good);
  h.send("robot1", 102, 10.5, good);  // backwards: older than 11.0 but within max_age
  h.send("robot1", 103, 5.0, good);   // stale: older than 11.0 by more than max_age
  h.send("robot2", 104, 12.0, good);  // a teammate's frame: ignored, not dropped
  for (unsigned long long k = 105; k < 115; ++k)
    h.send("robot1", k, 11.0 + 0.01 * static_cast<double>(k), good);
  ASSERT_TRUE(test::wait_until([&] { return h.landmarks().back().frame_id() >= 114; }, 3s));
  for (const auto& f : h.landmarks()) {
    EXPECT_NE(f.frame_id(), 102u) << "a backwards frame was published";
    EXPECT_NE(f.frame_id(), 103u) << "a stale frame was published";
    EXPECT_NE(f.frame_id(), 104u) << "another robot's frame was published";
    EXPECT_EQ(f.robot_id(), "robot1");
    // With an identity camera the body frame is the camera frame.
    ASSERT_EQ(f.items().size(), 1u);
    EXPECT_DOUBLE_EQ(f.items()[0].x(), 2.0);
  }
  ASSERT_TRUE(test::wait_until(
      [&] {
        const auto health = h.health();
        return health && parse_detail(health->detail().c_str())["stale"] == 1 && health->published() >= 11;
      },
      4s))
      << detail_of(h);
  const msg::Health health = *h.health();
  EXPECT_EQ(parse_detail(health.detail().c_str())["backwards"], 1u) << health.detail().c_str();
  EXPECT_EQ(health.dropped(), 2u) << health.detail().c_str();
  EXPECT_EQ(health.received(), health.published() + 2) << "robot2's frame was counted";
  EXPECT_TRUE(h.process().running()) << "ilm-perception died";
}

// ---- camera_detections ------------------------------------------------------------------------

std::string adultsize_path() {
  return std::string(ILM_SOURCE_DIR) + "/config/robot/adultsize.yaml";
}

/// Ground points the AdultSize camera sees from its default pose below, and one pixel above the
/// horizon (refused).
const std::vector<Eigen::Vector3d> kGroundPoints = {{2.0, 0.5, 0.0}, {4.0, -1.0, 0.0}, {6.5, 1.2, 0.0}};
const Eigen::Vector2d kSkyPixel(320.0, 10.0);

/// A camera frame of the AdultSize robot file's camera showing kGroundPoints (their exact pixels
/// through cv::projectPoints) and kSkyPixel: with the camera pose whole, or (head_form) with head and
/// torso angles for which the robot file's chain gives the pose.
camera::CameraFrame known_frame(bool head_form) {
  const RobotConfig robot = load_robot_config(adultsize_path());
  camera::CameraFrame frame;
  frame.intrinsics = robot.camera;
  frame.head = {0.1, 0.35};
  frame.torso = {0.01, 0.02};
  const camera::CameraPose pose = head_form
                                      ? camera::camera_pose_of(robot.kinematics, frame.head, frame.torso)
                                      : camera::CameraPose{0.05, 0.02, 1.25, 0.01, 0.35, 0.1};
  if (!head_form) frame.camera_pose = pose;
  const LandmarkType types[] = {LandmarkType::L, LandmarkType::T, LandmarkType::X};
  for (std::size_t i = 0; i < kGroundPoints.size(); ++i) {
    const auto pixel = camera::project_to_pixel(robot.camera, pose, kGroundPoints[i]);
    EXPECT_TRUE(pixel) << "ground point " << i << " is not in the image";
    if (pixel) frame.pixels.push_back({types[i], *pixel, 0.9});
  }
  frame.pixels.push_back({LandmarkType::GoalPost, kSkyPixel, 0.9});
  return frame;
}

msg::CameraDetections camera_sample(const camera::CameraFrame& frame, unsigned long long id, double t) {
  return dds::to_msg(frame, "robot1", dds::to_stamp(t), id, "head");
}

/// What the camera model gives for `frame` with the robot file's projection settings: the
/// observations ilm-perception must publish.
std::vector<Observation> expected_observations(const camera::CameraFrame& frame) {
  const RobotConfig robot = load_robot_config(adultsize_path());
  camera::FrameProjector projector(robot.projection(),
                                   camera::RobotDescription{robot.kinematics, robot.camera});
  std::vector<Observation> out;
  EXPECT_FALSE(projector.project(frame, out).has_value());
  return out;
}

void expect_landmarks(const msg::Landmarks& got, const std::vector<Observation>& expected) {
  ASSERT_EQ(got.items().size(), kGroundPoints.size()) << "frame " << got.frame_id();
  ASSERT_EQ(expected.size(), kGroundPoints.size());
  for (std::size_t i = 0; i < kGroundPoints.size(); ++i) {
    const msg::LandmarkDetection& d = got.items()[i];
    // The projection of the exact pixel lands on the ground point (the model's round trip).
    EXPECT_NEAR(d.x(), kGroundPoints[i].x(), 1e-6) << i;
    EXPECT_NEAR(d.y(), kGroundPoints[i].y(), 1e-6) << i;
    EXPECT_EQ(d.type(), dds::to_msg(expected[i].type));
    EXPECT_DOUBLE_EQ(d.confidence(), 0.9);
    const Eigen::Matrix2d c = dds::point_covariance_from_msg(d.covariance());
    EXPECT_TRUE(c.isApprox(expected[i].covariance, 1e-9)) << i << ": got\n"
                                                          << c << "\nexpected\n"
                                                          << expected[i].covariance;
    EXPECT_GT(c(0, 0), 0.0) << i;
  }
  // Far points are less certain than near ones (the range part grows with the distance).
  EXPECT_GT(got.items()[2].covariance()[0], got.items()[0].covariance()[0]);
}

TEST(PerceptionService, CameraFramesBecomeLandmarksWithTheirCovariances) {
  PerceptionHarness h(test::domain(3), {"--robot", adultsize_path()});
  ASSERT_TRUE(h.camera_connected()) << "no DDS match with ilm-perception within 10 s";
  const camera::CameraFrame whole = known_frame(false), head = known_frame(true);
  unsigned long long id = 0;
  ASSERT_TRUE(test::wait_until(
      [&] {
        ++id;
        h.send_camera(camera_sample(whole, id, 100.0 + 0.05 * static_cast<double>(id)));
        return !h.landmarks().empty();
      },
      5s));
  const unsigned long long first = id + 1;
  for (int k = 0; k < 10; ++k) {
    ++id;
    h.send_camera(camera_sample(k % 2 ? head : whole, id, 100.0 + 0.05 * static_cast<double>(id)));
  }
  ASSERT_TRUE(test::wait_until([&] { return h.landmarks().back().frame_id() == id; }, 3s));
  const std::vector<Observation> from_whole = expected_observations(whole);
  const std::vector<Observation> from_head = expected_observations(head);
  int checked_head = 0;
  for (const msg::Landmarks& f : h.landmarks()) {
    if (f.frame_id() < first) continue;
    const bool is_head = (f.frame_id() - first) % 2 == 1;
    checked_head += is_head;
    expect_landmarks(f, is_head ? from_head : from_whole);
  }
  EXPECT_GE(checked_head, 3) << "too few head-angle frames came out";
  // Each frame's pixel above the horizon was refused and counted; nothing was malformed.
  const unsigned long long published = h.landmarks().size();
  ASSERT_TRUE(test::wait_until(
      [&] {
        const auto health = h.health();
        return health && health->published() >= published;
      },
      4s))
      << detail_of(h);
  auto counts = parse_detail(h.health()->detail().c_str());
  const unsigned long long frames = counts["camera_frames"];
  EXPECT_EQ(frames, h.health()->received());
  EXPECT_EQ(h.health()->published(), frames) << "every camera frame comes out";
  EXPECT_EQ(counts["above_horizon"], frames) << detail_of(h);
  EXPECT_EQ(counts["pixels_projected"], 3 * frames) << detail_of(h);
  EXPECT_EQ(counts["camera_no_robot"] + counts["camera_no_model"] + counts["camera_bad_model"] +
                counts["camera_bad_pose"],
            0u)
      << detail_of(h);
  EXPECT_EQ(h.health()->dropped(), frames) << "the refused pixels are the only drops: " << detail_of(h);
}

TEST(PerceptionService, MalformedCameraFramesAndHeadAnglesWithoutRobotFileAreDroppedAndCounted) {
  PerceptionHarness h(test::domain(4), {});  // no --robot
  ASSERT_TRUE(h.camera_connected());
  const camera::CameraFrame whole = known_frame(false);
  unsigned long long id = 0;
  double t = 100.0;
  ASSERT_TRUE(test::wait_until(
      [&] {
        h.send_camera(camera_sample(whole, ++id, t += 0.05));
        return !h.landmarks().empty();
      },
      5s));
  const unsigned long long good_before = id;
  std::map<std::string, unsigned long long> sent;
  const auto send_bad = [&](msg::CameraDetections s, const std::string& reason) {
    s.frame_id(++id);
    s.stamp(dds::to_stamp(t += 0.05));
    h.send_camera(s);
    ++sent[reason];
  };
  for (int k = 0; k < 3; ++k) {
    send_bad(camera_sample(known_frame(true), 0, 0), "camera_no_robot");  // head angles, no robot file
    msg::CameraDetections empty = camera_sample(whole, 0, 0);
    empty.camera(msg::CameraModel{});
    send_bad(empty, "camera_no_model");
    msg::CameraDetections nan_focal = camera_sample(whole, 0, 0);
    nan_focal.camera().fx(std::nan(""));
    send_bad(nan_focal, "camera_bad_model");
    msg::CameraDetections huge = camera_sample(whole, 0, 0);
    huge.camera().width(1000000);
    send_bad(huge, "camera_bad_model");
    msg::CameraDetections model = camera_sample(whole, 0, 0);
    model.camera().distortion_model(static_cast<msg::DistortionModel>(9));
    send_bad(model, "camera_bad_model");
    msg::CameraDetections nan_pose = camera_sample(whole, 0, 0);
    nan_pose.camera_pose().pitch(std::nan(""));
    send_bad(nan_pose, "camera_bad_pose");
  }
  // Still projecting: a good frame after them comes out.
  const unsigned long long last_good = ++id;
  ASSERT_TRUE(test::wait_until(
      [&] {
        h.send_camera(camera_sample(whole, last_good, t + 0.05));
        return h.landmarks().back().frame_id() == last_good;
      },
      3s));
  for (const msg::Landmarks& f : h.landmarks())
    EXPECT_TRUE(f.frame_id() <= good_before || f.frame_id() == last_good)
        << "malformed frame " << f.frame_id() << " was published";
  EXPECT_EQ(h.landmarks().back().items().size(), kGroundPoints.size());
  ASSERT_TRUE(test::wait_until(
      [&] {
        const auto health = h.health();
        return health && parse_detail(health->detail().c_str())["camera_bad_pose"] == sent["camera_bad_pose"];
      },
      4s))
      << detail_of(h);
  auto counts = parse_detail(h.health()->detail().c_str());
  for (const auto& [reason, n] : sent) EXPECT_EQ(counts[reason], n) << reason << ": " << detail_of(h);
  EXPECT_TRUE(h.process().running()) << "ilm-perception died";
}

/// Runs ilm-perception with `args`, returns (exit code, stderr + stdout).
std::pair<int, std::string> run_capture(const std::string& args) {
  return test::run_capture(test::service_binary("ilm-perception"), args);
}

TEST(PerceptionService, BadConfigExitsNonZeroNamingFileAndKey) {
  const TempDir dir;
  const std::string bad = dir.write("bad.yaml", "camera:\n  yaw: 9.0\n");
  const auto [code, output] = run_capture("--domain " + std::to_string(test::domain(2)) + " --config " + bad);
  EXPECT_NE(code, 0);
  EXPECT_NE(output.find(bad), std::string::npos) << output;
  EXPECT_NE(output.find("camera.yaw"), std::string::npos) << output;
  const auto [code2, output2] = run_capture("--domain " + std::to_string(test::domain(2)) + " --config " +
                                            dir.write("u.yaml", "max_rnage: 3\n"));
  EXPECT_NE(code2, 0);
  EXPECT_NE(output2.find("max_rnage"), std::string::npos) << output2;
}

}  // namespace
}  // namespace ilm
