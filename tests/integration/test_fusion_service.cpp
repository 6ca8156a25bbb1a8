// ilm-fusion as a real process over loopback DDS, fed by the test as a robot would be: odometry
// at 100 Hz from a simulated straight walk, and pose estimates stamped with their observation
// time. It publishes fused_state at the odometry rate, is not localized before the first estimate,
// tracks the walk, applies late estimates through the replay, gates a far one, drops malformed
// samples with a counter, stops on SIGTERM, and a new instance resumes from the old one's state.
// Each test runs on its own DDS domain (test::domain, tests/domains.txt).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

#include "child_process.hpp"
#include "game_state_sample.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/sim/odometry.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr double kT0 = 1000.0;    // [s] stamp of the first odometry sample
constexpr double kSpeed = 0.5;    // [m/s] straight along +x
constexpr double kPeriod = 0.01;  // [s] 100 Hz odometry
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The simulated robot's true pose at stamp t.
Pose2 truth(double t) {
  return {-3.0 + kSpeed * (t - kT0), 0.5, 0.0};
}

std::vector<std::string> fusion_command(int domain) {
  return {test::service_binary("ilm-fusion"),
          "--domain",
          std::to_string(domain),
          "--robot-id",
          "robot1",
          "--config",
          std::string(ILM_SOURCE_DIR) + "/config/localizer/ilm.yaml"};
}

struct Received {
  msg::FusedState state;
  Clock::time_point at;
};

/// The test's side: publishes odometry in a thread, sends estimates, records fused_state.
class FusionHarness {
 public:
  explicit FusionHarness(int domain)
      : participant_(domain, dds::default_profiles_path(), "test_fusion_service"),
        odometry_(participant_, "odometry"),
        estimates_(participant_, "pose_estimate"),
        game_state_(participant_, "game_state"),
        fused_(participant_, "fused_state",
               [this](const msg::FusedState& s, const dds::fdds::SampleInfo&) {
                 std::lock_guard<std::mutex> lock(mutex_);
                 received_.push_back({s, Clock::now()});
               }),
        health_(participant_, "health", [this](const msg::Health& h, const dds::fdds::SampleInfo&) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (h.process() == "ilm-fusion") health_sample_ = h;
        }) {}
  ~FusionHarness() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

  bool connected() {
    return test::wait_until([&] { return odometry_.matched() > 0 && fused_.matched() > 0; }, 10s);
  }
  /// Odometry of the walk at 100 Hz, paced by the wall clock, with a little noise.
  void start_walking() {
    thread_ = std::thread([this] {
      std::mt19937 rng(7);
      sim::OdometryNoise noise;
      noise.increment = 0.002;
      const auto start = Clock::now();
      for (long k = 0; !stop_; ++k) {
        std::this_thread::sleep_until(start + std::chrono::microseconds(10000 * k));
        double t = kT0 + kPeriod * static_cast<double>(k);
        Odometry u = sim::noisy_odometry({kSpeed, 0.0, 0.0}, kPeriod, noise, rng);
        if (const int bad = bad_left_.load(); bad > 0) {
          bad_left_ = bad - 1;
          switch (bad % 4) {  // NaN, too fast, infinite yaw rate, stamp going backwards
            case 0:
              u.v_forward = kNaN;
              break;
            case 1:
              u.v_forward = 15.0;
              break;
            case 2:
              u.yaw_rate = std::numeric_limits<double>::infinity();
              break;
            default:
              t -= 1.0;
              break;
          }
        }
        msg::Odometry sample;
        sample.robot_id("robot1");
        sample.stamp(dds::to_stamp(t));
        sample.v_forward(u.v_forward);
        sample.v_side(u.v_side);
        sample.yaw_rate(u.yaw_rate);
        odometry_.write(sample);
        now_ = t;
      }
    });
    ASSERT_TRUE(test::wait_until([&] { return !fused().empty(); }, 5s)) << "no fused_state for odometry";
  }
  void inject_bad_odometry(int count) { bad_left_ = count; }
  double now() const { return now_; }  ///< [s] stamp of the latest odometry sample sent

  void send_estimate(double t, const Pose2& pose, double variance, unsigned long long frame_id,
                     const std::string& robot_id = "robot1") {
    msg::PoseEstimate e;
    e.robot_id(robot_id);
    e.stamp(dds::to_stamp(t));
    e.frame_id(frame_id);
    e.solver("ilm");
    e.status(msg::POSE_OK);
    e.pose(dds::to_msg(pose));
    e.covariance({variance, 0, 0, 0, variance, 0, 0, 0, variance / 4.0});
    estimates_.write(e);
  }
  std::vector<Received> fused() {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }
  bool game_connected() {
    return test::wait_until([&] { return game_state_.matched() > 0; }, 10s);
  }
  /// What ilm-gamecontroller publishes for robot1 while playing, with this penalty.
  void game(msg::GamePenalty penalty) {
    game_state_.write(test::heard_game_state("robot1", msg::GAME_PLAYING, penalty));
  }
  std::optional<msg::FusedState> latest() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (received_.empty()) return std::nullopt;
    return received_.back().state;
  }
  void clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    received_.clear();
  }
  std::optional<msg::Health> health() {
    std::lock_guard<std::mutex> lock(mutex_);
    return health_sample_;
  }
  /// Sends an exact estimate until the fusion reports itself localized.
  bool localize() {
    unsigned long long id = 1;
    return test::wait_until(
        [&] {
          const double t = now();
          send_estimate(t, truth(t), 0.0004, id++);
          return test::wait_until([&] { return latest() && latest()->localized(); }, 200ms);
        },
        5s);
  }

 private:
  dds::Participant participant_;
  dds::Writer<msg::Odometry, msg::OdometryPubSubType> odometry_;
  dds::Writer<msg::PoseEstimate, msg::PoseEstimatePubSubType> estimates_;
  dds::Writer<msg::GameState, msg::GameStatePubSubType> game_state_;
  std::mutex mutex_;
  std::vector<Received> received_;
  std::optional<msg::Health> health_sample_;
  std::atomic<bool> stop_{false};
  std::atomic<int> bad_left_{0};
  std::atomic<double> now_{kT0};
  std::thread thread_;
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused_;
  dds::Reader<msg::Health, msg::HealthPubSubType> health_;
};

/// Position error of a fused state against the walk at its stamp [m].
double error(const msg::FusedState& s) {
  return position_distance(dds::from_msg(s.pose()), truth(dds::to_seconds(s.stamp())));
}

TEST(FusionService, FlowsAtOdometryRateTracksTheWalkAndStopsOnSigterm) {
  test::ChildProcess fusion(fusion_command(test::domain(0)));
  FusionHarness h(test::domain(0));
  ASSERT_TRUE(h.connected()) << "no DDS match with ilm-fusion within 10 s";
  h.start_walking();
  std::this_thread::sleep_for(300ms);  // the subject: 300 ms of odometry alone never localizes
  for (const auto& r : h.fused()) EXPECT_FALSE(r.state.localized()) << "localized before any estimate";

  const auto window_start = Clock::now();
  std::this_thread::sleep_for(2s);  // the subject: the rate over a 2 s window
  long in_window = 0;
  for (const auto& r : h.fused())
    if (r.at >= window_start && r.at < window_start + 2s) ++in_window;
  EXPECT_GE(in_window, 140) << "fused_state at " << in_window / 2 << " Hz for 100 Hz odometry";

  ASSERT_TRUE(h.localize()) << "an exact estimate did not localize the fusion";
  std::this_thread::sleep_for(500ms);  // the subject: 0.5 s of odometry alone after the fix
  const auto s = h.latest();
  EXPECT_TRUE(s->localized());
  EXPECT_LT(error(*s), 0.05) << "fused pose does not follow the walk after an estimate";
  EXPECT_EQ(s->last_solver(), "ilm");

  fusion.signal(SIGTERM);
  const auto status = fusion.wait_for_exit(2s);
  ASSERT_TRUE(status.has_value()) << "ilm-fusion did not stop within 2 s of SIGTERM";
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0);
}

TEST(FusionService, LateEstimateIsAppliedAtItsStampThroughTheReplay) {
  test::ChildProcess fusion(fusion_command(test::domain(1)));
  FusionHarness h(test::domain(1));
  ASSERT_TRUE(h.connected());
  h.start_walking();
  // A vague first fix, 0.4 m off sideways: localized, but uncertain.
  const double t_first = h.now();
  h.send_estimate(t_first, {truth(t_first).x, truth(t_first).y + 0.4, 0.0}, 1.0, 1);
  ASSERT_TRUE(test::wait_until([&] { return h.latest()->localized(); }, 3s));
  // 0.5 s of walk after the first fix (odometry stamps), so that the late estimate's stamp comes after it.
  ASSERT_TRUE(test::wait_until([&] { return h.now() > t_first + 0.5; }, 3s)) << "odometry stopped";
  // A precise estimate of the frame observed 0.3 s ago. Applied at its stamp and re-predicted, it
  // puts the fused pose on the walk; applied now it would drag x back 0.15 m (the walk since).
  const double t_late = h.now() - 0.3;
  h.send_estimate(t_late, truth(t_late), 0.0004, 2);
  ASSERT_TRUE(test::wait_until([&] { return h.latest()->last_frame_id() == 2; }, 3s))
      << "the late estimate was not applied";
  // 10 states (0.1 s of odometry) predicted on from the replayed one.
  ASSERT_TRUE(test::wait_until(
      [&] {
        int with_it = 0;
        for (const auto& r : h.fused()) with_it += r.state.last_frame_id() == 2;
        return with_it >= 10;
      },
      3s));
  const auto s = *h.latest();
  EXPECT_NEAR(dds::to_seconds(s.last_estimate_stamp()), t_late, 1e-6);
  EXPECT_NEAR(s.pose().x(), truth(dds::to_seconds(s.stamp())).x, 0.05) << "not replayed";
  EXPECT_NEAR(s.pose().y(), truth(0.0).y, 0.05) << "the late estimate did not correct the offset";
}

TEST(FusionService, GatesAnEstimateTenMetresOff) {
  test::ChildProcess fusion(fusion_command(test::domain(2)));
  FusionHarness h(test::domain(2));
  ASSERT_TRUE(h.connected());
  h.start_walking();
  ASSERT_TRUE(h.localize());
  // Stamped after the fix (an earlier stamp would come first in the replay, before the fix): 0.5 s
  // of walk after it (odometry stamps).
  const double fixed_at = dds::to_seconds(h.latest()->last_estimate_stamp());
  ASSERT_TRUE(test::wait_until([&] { return h.now() > fixed_at + 0.5; }, 3s)) << "odometry stopped";
  h.clear();
  const double t = h.now() - 0.1;
  h.send_estimate(t, {truth(t).x + 10.0, truth(t).y, 0.0}, 0.0004, 99);
  std::this_thread::sleep_for(500ms);  // the subject: no jump during the 0.5 s after the outlier
  const auto after = h.fused();
  ASSERT_GT(after.size(), 20u);
  for (const auto& r : after) {
    EXPECT_LT(error(r.state), 0.1) << "the fused pose jumped towards a 10 m outlier";
    EXPECT_NE(r.state.last_frame_id(), 99u) << "the outlier counts as applied";
  }
  ASSERT_TRUE(test::wait_until(
      [&] { return h.health() && h.health()->detail().to_string().find("gated 1") != std::string::npos; },
      3s))
      << "health does not report the gated estimate";
}

// The GameController's penalty (game_state): penalized and carried, fusion takes no estimate and
// says so in health; put back, it takes the solver's first fix from the re-entry poses at once, 10 m
// from where it was (the same fix before the penalty is gated out: GatesAnEstimateTenMetresOff).
TEST(FusionService, HoldsWhilePenalizedAndTakesTheFixWhereTheRobotIsPutBack) {
  test::ChildProcess fusion(fusion_command(test::domain(5)));
  FusionHarness h(test::domain(5));
  ASSERT_TRUE(h.connected() && h.game_connected());
  h.start_walking();
  ASSERT_TRUE(h.localize());
  h.game(msg::PENALTY_NONE);
  h.game(msg::PENALTY_PUSHING);
  ASSERT_TRUE(test::wait_until(
      [&] { return h.health() && h.health()->detail().to_string().find("penalized") != std::string::npos; },
      3s))
      << "health does not say penalized";
  const double t_held = h.now() - 0.05;
  h.send_estimate(t_held, truth(t_held), 0.0004, 50);
  std::this_thread::sleep_for(300ms);  // the subject: no estimate taken while penalized
  for (const auto& r : h.fused())
    EXPECT_NE(r.state.last_frame_id(), 50u) << "an estimate taken while penalized";
  h.game(msg::PENALTY_NONE);
  std::this_thread::sleep_for(200ms);  // the unpenalize's way to fusion: no sample says it arrived
  const double t = h.now() - 0.05;
  const Pose2 put_back{truth(t).x + 10.0, truth(t).y, 0.0};
  ASSERT_TRUE(test::wait_until(
      [&] {
        h.send_estimate(t, put_back, 0.0004, 99);
        return test::wait_until([&] { return h.latest() && h.latest()->last_frame_id() == 99u; }, 200ms);
      },
      3s))
      << "the fix where the robot was put back was not taken";
  EXPECT_LT(position_distance(dds::from_msg(h.latest()->pose()), put_back), 0.5);
}

TEST(FusionService, DropsMalformedSamplesCountsThemAndKeepsFlowing) {
  test::ChildProcess fusion(fusion_command(test::domain(3)));
  FusionHarness h(test::domain(3));
  ASSERT_TRUE(h.connected());
  h.start_walking();
  ASSERT_TRUE(h.localize());
  h.inject_bad_odometry(8);  // NaN, 15 m/s, infinite yaw rate, 1 s backwards; twice
  const double t = h.now();
  h.send_estimate(t, {kNaN, 0.0, 0.0}, 0.0004, 50);
  // A spacing between writes: fusion's pose_estimate reader keeps the last 1, and whether it took
  // a sample is seen only in the health counts a second later.
  std::this_thread::sleep_for(50ms);
  h.send_estimate(t, truth(t), -0.01, 51);  // covariance not positive definite
  std::this_thread::sleep_for(50ms);
  h.send_estimate(t, truth(t), 0.0004, 52, "robot2");  // a teammate's: not ours to fuse
  ASSERT_TRUE(test::wait_until([&] { return h.health() && h.health()->dropped() >= 4; }, 4s))
      << "health.dropped = " << (h.health() ? h.health()->dropped() : 0) << ", expected >= 4";
  h.clear();
  EXPECT_TRUE(test::wait_until([&] { return h.fused().size() > 25u; }, 3s))
      << "fused_state stopped flowing after malformed samples";
  const auto after = h.fused();
  for (const auto& r : after) {
    EXPECT_TRUE(r.state.localized());
    EXPECT_LT(error(r.state), 0.05) << "a malformed sample moved the fused pose";
    EXPECT_LT(r.state.last_frame_id(), 50u) << "a malformed or a teammate's estimate was applied";
  }
  EXPECT_TRUE(fusion.running()) << "ilm-fusion died on malformed input";
}

TEST(FusionService, NewInstanceResumesFromThePreviousFusedState) {
  auto old_fusion = std::make_unique<test::ChildProcess>(fusion_command(test::domain(4)));
  FusionHarness h(test::domain(4));
  ASSERT_TRUE(h.connected());
  h.start_walking();
  ASSERT_TRUE(h.localize());
  // The replacement starts while the old instance still holds its transient-local fused_state
  // (a fused_state lives in its writer: once that process is gone, so is the sample).
  test::ChildProcess new_fusion(fusion_command(test::domain(4)));
  // Time for the new instance to discover the old one and read its fused_state: not visible from
  // here (both instances write fused_state), so a fixed allowance.
  std::this_thread::sleep_for(1500ms);
  old_fusion.reset();  // SIGTERM, reaped
  h.clear();
  // No estimate from here on: only a resumed state can be localized.
  ASSERT_TRUE(test::wait_until([&] { return h.fused().size() > 50u; }, 3s))
      << "the new instance publishes no fused_state";
  const auto after = h.fused();
  for (const auto& r : after) {
    EXPECT_TRUE(r.state.localized()) << "the new instance did not resume localized";
    EXPECT_LT(error(r.state), 0.1) << "the resumed pose is not the walk's";
  }
  EXPECT_TRUE(new_fusion.running());
}

}  // namespace
}  // namespace ilm
