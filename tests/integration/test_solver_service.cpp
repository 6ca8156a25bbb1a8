// ilm-solver as a real process over loopback DDS: it localizes landmark frames, answers every
// frame, drops malformed samples with a counter in `health`, ignores other robots' frames, and
// stops cleanly on SIGTERM. Each test runs on its own DDS domain.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <random>

#include "child_process.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/sim/camera.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;

/// The test's side of the DDS conversation with one ilm-solver process.
class SolverHarness {
 public:
  explicit SolverHarness(int domain)
      : solver_(
            {test::service_binary("ilm-solver"), "--domain", std::to_string(domain), "--robot-id", "robot1"}),
        participant_(domain, dds::default_profiles_path(), "test_solver_service"),
        landmarks_(participant_, "landmarks"),
        estimates_(participant_, "pose_estimate",
                   [this](const msg::PoseEstimate& e, const dds::fdds::SampleInfo&) {
                     std::lock_guard<std::mutex> lock(mutex_);
                     received_.push_back(e);
                   }),
        health_(participant_, "health", [this](const msg::Health& h, const dds::fdds::SampleInfo&) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (h.process() == "ilm-solver") last_health_ = h;
        }) {}

  bool connected() {
    return test::wait_until([&] { return landmarks_.matched() > 0 && estimates_.matched() > 0; }, 10s);
  }
  void send(const std::string& robot_id, unsigned long long frame_id, double t,
            const std::vector<msg::LandmarkDetection>& detections) {
    msg::Landmarks sample;
    sample.robot_id(robot_id);
    sample.frame_id(frame_id);
    sample.stamp(dds::to_stamp(t));
    sample.items(detections);
    landmarks_.write(sample);
  }
  std::vector<msg::PoseEstimate> estimates() {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }
  std::optional<msg::Health> health() {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_health_;
  }
  test::ChildProcess& solver() { return solver_; }

 private:
  test::ChildProcess solver_;
  dds::Participant participant_;
  dds::Writer<msg::Landmarks, msg::LandmarksPubSubType> landmarks_;
  std::mutex mutex_;
  std::vector<msg::PoseEstimate> received_;
  std::optional<msg::Health> last_health_;
  dds::Reader<msg::PoseEstimate, msg::PoseEstimatePubSubType> estimates_;
  dds::Reader<msg::Health, msg::HealthPubSubType> health_;
};

std::vector<msg::LandmarkDetection> noiseless_frame(const Pose2& pose) {
  static const FieldMap map = FieldMap::from_dimensions(FieldDimensions::adult_size());
  std::mt19937 rng(1);
  sim::DetectionNoise none;
  none.position_noise = 0.0;
  std::vector<msg::LandmarkDetection> out;
  for (const auto& d : sim::observe(map, pose, {}, none, rng)) {
    msg::LandmarkDetection m;
    m.type(dds::to_msg(d.observation.type));
    m.x(d.observation.p_body.x());
    m.y(d.observation.p_body.y());
    m.confidence(1.0);
    out.push_back(m);
  }
  return out;
}

// A robot standing on its own touch line, as the rules have it at kick-off.
const Pose2 kStart{-3.5, -4.5, M_PI / 2.0};

TEST(SolverService, LocalizesFramesAndStopsCleanly) {
  SolverHarness h(test::domain(0));
  ASSERT_TRUE(h.connected()) << "no DDS match with ilm-solver within 10 s";
  const auto frame = noiseless_frame(kStart);
  ASSERT_GT(frame.size(), 5u);
  for (unsigned long long k = 1; k <= 20; ++k) {
    h.send("robot1", k, 100.0 + 0.05 * static_cast<double>(k), frame);
    std::this_thread::sleep_for(20ms);  // the frames' rate: 50 Hz into a keep-last-1 reader
  }
  ASSERT_TRUE(test::wait_until([&] { return h.estimates().size() >= 15; }, 5s))
      << "only " << h.estimates().size() << " estimates for 20 frames";
  int ok = 0;
  for (const auto& e : h.estimates()) {
    EXPECT_EQ(e.robot_id(), "robot1");
    EXPECT_EQ(e.solver(), "ilm");
    EXPECT_GE(e.frame_id(), 1u);
    if (e.status() != msg::POSE_OK) continue;
    ++ok;
    EXPECT_NEAR(e.pose().x(), kStart.x, 1e-6);
    EXPECT_NEAR(e.pose().y(), kStart.y, 1e-6);
    EXPECT_NEAR(std::remainder(e.pose().theta() - kStart.theta, 2 * M_PI), 0.0, 1e-6);
    EXPECT_NEAR(dds::to_seconds(e.stamp()), 100.0 + 0.05 * static_cast<double>(e.frame_id()), 1e-6);
  }
  EXPECT_GE(ok, 15);

  h.solver().signal(SIGTERM);
  const auto status = h.solver().wait_for_exit(2s);
  ASSERT_TRUE(status.has_value()) << "ilm-solver did not stop within 2 s of SIGTERM";
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0);
}

TEST(SolverService, DropsMalformedFramesAndKeepsWorking) {
  SolverHarness h(test::domain(1));
  ASSERT_TRUE(h.connected());
  // `landmarks` is best effort, keep last 1: wait until frames get through, and space the
  // malformed ones so that none replaces another in the solver's reader.
  ASSERT_TRUE(test::wait_until(
      [&] {
        h.send("robot1", 1, 10.0, noiseless_frame(kStart));
        return !h.estimates().empty();
      },
      5s));
  auto bad_type = noiseless_frame(kStart);
  bad_type[0].type(static_cast<msg::LandmarkType>(77));  // an enumerator no IDL defines
  auto nan_frame = noiseless_frame(kStart);
  nan_frame[1].x(std::nan(""));
  const auto send_spaced = [&](const std::string& robot, unsigned long long id, double t,
                               const std::vector<msg::LandmarkDetection>& frame) {
    h.send(robot, id, t, frame);
    std::this_thread::sleep_for(30ms);  // a spacing: a malformed frame gets no answer to wait for
  };
  send_spaced("robot1", 101, 11.0, bad_type);
  send_spaced("robot1", 102, 11.05, nan_frame);
  send_spaced("robot1", 103, 9.0, noiseless_frame(kStart));   // older than the last frame: stale
  send_spaced("robot2", 104, 11.1, noiseless_frame(kStart));  // another robot's frame: not ours
  for (unsigned long long k = 105; k < 115; ++k)
    send_spaced("robot1", k, 11.0 + 0.05 * static_cast<double>(k - 100), noiseless_frame(kStart));
  ASSERT_TRUE(test::wait_until(
      [&] {
        const auto estimates = h.estimates();
        return !estimates.empty() && estimates.back().frame_id() >= 114;
      },
      5s));
  bool saw_invalid = false;
  for (const auto& e : h.estimates()) {
    EXPECT_NE(e.frame_id(), 101u) << "a frame with an unknown type was solved";
    EXPECT_NE(e.frame_id(), 103u) << "a stale frame was solved";
    EXPECT_NE(e.frame_id(), 104u) << "another robot's frame was solved";
    if (e.frame_id() == 102) saw_invalid = e.status() == msg::POSE_INVALID_INPUT;
  }
  EXPECT_TRUE(saw_invalid) << "the NaN frame was not answered with POSE_INVALID_INPUT";
  EXPECT_EQ(h.estimates().back().status(), msg::POSE_OK);
  ASSERT_TRUE(test::wait_until([&] { return h.health() && h.health()->dropped() >= 3; }, 3s))
      << "health does not count the three dropped frames";
  EXPECT_TRUE(h.solver().running()) << "ilm-solver died on malformed input";
}

}  // namespace
}  // namespace ilm
