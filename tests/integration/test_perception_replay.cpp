// ilm-perception --replay FILE.mcap as a real process over loopback DDS: a recording made by an
// independent writer (tools/mcap-check/log_to_mcap.mjs: @mcap/core and Foxglove's CDR writers) from
// a simulated walk comes out as `landmarks` with the walk's body-frame landmarks and stamps, its
// odometry on `odometry`, at the recording's pace, and the process exits 0 at its end. Both kinds of
// recording: a ROS 2 bag of soccer_vision_3d_msgs markings and goal posts with nav_msgs odometry
// (zstd chunks), and our own topics (what ilm-monitor's run.mcap holds). A malformed file exits
// non-zero naming it before any DDS. Each test runs on its own DDS domain.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include "child_process.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/recording/jsonl_log.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;

/// The first `seconds` of the shipped sample log (a simulated walk with its ground truth).
std::vector<std::string> walk_lines(double seconds) {
  std::ifstream in(std::string(ILM_SOURCE_DIR) + "/tests/data/sample_log.jsonl");
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) {
    recording::Record r;
    if (recording::parse_line(line, r) || r.kind == recording::Record::Kind::Ignored) continue;
    const double t = r.kind == recording::Record::Kind::Frame ? r.frame.t : r.odometry.t;
    if (t > seconds) break;
    out.push_back(line);
  }
  return out;
}

/// Writes the walk as an MCAP file of `format` ("ros2" or "ilm") with the independent writer.
std::string write_recording(const TempDir& dir, const std::vector<std::string>& lines,
                            const std::string& format) {
  const std::string log = dir.path("walk.jsonl"), mcap = dir.path("walk_" + format + ".mcap");
  std::ofstream out(log);
  for (const std::string& l : lines) out << l << '\n';
  out.close();
  const std::string command = "node " + std::string(ILM_SOURCE_DIR) + "/tools/mcap-check/log_to_mcap.mjs " +
                              log + " " + mcap + " --format " + format + " --source " + ILM_SOURCE_DIR +
                              " > " + dir.path("writer.out") + " 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  return mcap;
}

struct Received {
  msg::Landmarks sample;
  std::chrono::steady_clock::time_point arrival;
};

/// The test's readers of what the replaying perception publishes.
class ReplayHarness {
 public:
  explicit ReplayHarness(int domain)
      : participant_(domain, dds::default_profiles_path(), "test_perception_replay"),
        landmarks_reader_(participant_, "landmarks",
                          [this](const msg::Landmarks& l, const dds::fdds::SampleInfo&) {
                            std::lock_guard<std::mutex> lock(mutex_);
                            landmarks_.push_back({l, std::chrono::steady_clock::now()});
                          }),
        odometry_reader_(participant_, "odometry",
                         [this](const msg::Odometry& o, const dds::fdds::SampleInfo&) {
                           std::lock_guard<std::mutex> lock(mutex_);
                           odometry_.push_back(o);
                         }) {}
  std::vector<Received> landmarks() {
    std::lock_guard<std::mutex> lock(mutex_);
    return landmarks_;
  }
  std::vector<msg::Odometry> odometry() {
    std::lock_guard<std::mutex> lock(mutex_);
    return odometry_;
  }

 private:
  dds::Participant participant_;
  std::mutex mutex_;
  std::vector<Received> landmarks_;
  std::vector<msg::Odometry> odometry_;
  dds::Reader<msg::Landmarks, msg::LandmarksPubSubType> landmarks_reader_;
  dds::Reader<msg::Odometry, msg::OdometryPubSubType> odometry_reader_;
};

/// Replays `mcap` on `domain` and checks what came out against the walk's records.
void replay_and_check(int domain, const std::string& mcap, const std::vector<std::string>& lines,
                      const std::string& robot_id) {
  std::vector<recording::FrameRecord> frames;
  std::vector<recording::OdometryRecord> odometry;
  for (const std::string& line : lines) {
    recording::Record r;
    ASSERT_FALSE(recording::parse_line(line, r));
    if (r.kind == recording::Record::Kind::Frame) frames.push_back(r.frame);
    if (r.kind == recording::Record::Kind::Odometry) odometry.push_back(r.odometry);
  }
  ReplayHarness harness(domain);
  test::ChildProcess perception({test::service_binary("ilm-perception"), "--domain", std::to_string(domain),
                                 "--robot-id", robot_id, "--replay", mcap, "--wait-for-subscriber", "10"});
  const auto status = perception.wait_for_exit(60s);
  ASSERT_EQ(test::exit_problem(status), "") << "ilm-perception --replay " << mcap;
  std::this_thread::sleep_for(200ms);  // the last samples on their way
  const std::vector<Received> got = harness.landmarks();
  std::printf("%s: %zu of %zu frames came out as landmarks, %zu of %zu odometry samples\n", mcap.c_str(),
              got.size(), frames.size(), harness.odometry().size(), odometry.size());
  // Best effort on loopback at the recording's 20 Hz: every frame, give or take one lost sample.
  ASSERT_GE(got.size() + 1, frames.size());
  ASSERT_LE(got.size(), frames.size());
  std::map<long long, const recording::FrameRecord*> by_stamp;  // [us]
  for (const auto& f : frames) by_stamp[std::llround(f.t * 1e6)] = &f;
  for (const Received& r : got) {
    const msg::Landmarks& l = r.sample;
    EXPECT_EQ(l.robot_id().to_string(), robot_id);
    const auto it = by_stamp.find(std::llround(dds::to_seconds(l.stamp()) * 1e6));
    ASSERT_NE(it, by_stamp.end()) << "a landmarks sample of a stamp the recording has no frame of";
    const recording::FrameRecord& f = *it->second;
    ASSERT_EQ(l.items().size(), f.landmarks.size()) << "at t=" << f.t;
    // The same landmarks, L/T/X and goal posts alike; the order within the frame may differ (a ROS
    // bag gives intersections and posts in two arrays).
    for (const Observation& o : f.landmarks) {
      const bool found =
          std::any_of(l.items().begin(), l.items().end(), [&](const msg::LandmarkDetection& d) {
            return dds::from_msg(d.type()) == o.type && std::abs(d.x() - o.p_body.x()) < 1e-9 &&
                   std::abs(d.y() - o.p_body.y()) < 1e-9 && std::abs(d.confidence() - o.confidence) < 1e-6;
          });
      EXPECT_TRUE(found) << "landmark (" << o.p_body.x() << ", " << o.p_body.y() << ") of t=" << f.t
                         << " missing";
    }
  }
  // The recording's pace, not as fast as possible: the frames cannot come out faster than they
  // were recorded (a lower bound only: a loaded machine makes them later, never earlier).
  const double recorded = frames.back().t - frames.front().t;
  const double played = std::chrono::duration<double>(got.back().arrival - got.front().arrival).count();
  EXPECT_GT(played, 0.8 * recorded) << "played " << played << " s of a " << recorded << " s recording";
  // Odometry, best effort at 100 Hz: nearly all of it, with the recorded values.
  const std::vector<msg::Odometry> odo = harness.odometry();
  EXPECT_GT(odo.size(), 0.9 * static_cast<double>(odometry.size()));
  std::map<long long, const recording::OdometryRecord*> odometry_by_stamp;
  for (const auto& o : odometry) odometry_by_stamp[std::llround(o.t * 1e6)] = &o;
  for (const msg::Odometry& o : odo) {
    const auto it = odometry_by_stamp.find(std::llround(dds::to_seconds(o.stamp()) * 1e6));
    ASSERT_NE(it, odometry_by_stamp.end());
    EXPECT_DOUBLE_EQ(o.v_forward(), it->second->odometry.v_forward);
    EXPECT_DOUBLE_EQ(o.yaw_rate(), it->second->odometry.yaw_rate);
  }
}

TEST(PerceptionReplay, ARosBagOfMarkingsAndGoalpostsComesOutAsTheWalksLandmarksAtItsPace) {
  const TempDir dir;
  const std::vector<std::string> lines = walk_lines(3.0);
  replay_and_check(test::domain(0), write_recording(dir, lines, "ros2"), lines, "robot7");
}

TEST(PerceptionReplay, OurOwnRecordingComesOutAsItsDetections) {
  const TempDir dir;
  const std::vector<std::string> lines = walk_lines(3.0);
  replay_and_check(test::domain(1), write_recording(dir, lines, "ilm"), lines, "robot1");
}

TEST(PerceptionReplay, AMalformedRecordingExitsNonZeroNamingTheFile) {
  const TempDir dir;
  const std::string bad = dir.write("bad.mcap", "not an mcap file at all");
  const std::string err = dir.path("err.txt");
  const std::string command = test::service_binary("ilm-perception") + " --domain " +
                              std::to_string(test::domain(1)) + " --replay " + bad + " 2> " + err;
  EXPECT_NE(std::system(command.c_str()), 0);
  std::ifstream in(err);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find(bad + ": offset 0: not an MCAP file (bad magic)"), std::string::npos) << text;
}

}  // namespace
}  // namespace ilm
