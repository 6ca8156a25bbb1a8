// ilm-solver as a real process over loopback DDS: it localizes landmark frames, answers every
// frame, drops malformed samples with a counter in `health`, ignores other robots' frames, and
// stops cleanly on SIGTERM. Each test runs on its own DDS domain.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <random>
#include <thread>

#include "child_process.hpp"
#include "game_state_sample.hpp"
#include "ilm/dds/control.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/team.hpp"
#include "ilm/sim/camera.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;

/// The test's side of the DDS conversation with one ilm-solver process.
class SolverHarness {
 public:
  explicit SolverHarness(int domain, const std::vector<std::string>& extra_args = {})
      : solver_(solver_command(domain, extra_args)),
        participant_(domain, dds::default_profiles_path(), "test_solver_service"),
        landmarks_(participant_, "landmarks"),
        control_(participant_, "control"),
        game_state_(participant_, "game_state"),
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
  bool game_connected() {
    return test::wait_until([&] { return control_.matched() > 0 && game_state_.matched() > 0; }, 10s);
  }
  void set_pose(const Pose2& pose) {
    control_.write(dds::make_control("robot1", msg::CONTROL_SET_POSE, pose, ""));
  }
  /// What ilm-gamecontroller publishes for robot1 while its GameController is alive.
  void game(msg::GamePlayState state, msg::GamePenalty penalty) {
    game_state_.write(test::heard_game_state("robot1", state, penalty));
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
  static std::vector<std::string> solver_command(int domain, const std::vector<std::string>& extra_args) {
    std::vector<std::string> argv{test::service_binary("ilm-solver"), "--domain", std::to_string(domain),
                                  "--robot-id", "robot1"};
    argv.insert(argv.end(), extra_args.begin(), extra_args.end());
    return argv;
  }

  test::ChildProcess solver_;
  dds::Participant participant_;
  dds::Writer<msg::Landmarks, msg::LandmarksPubSubType> landmarks_;
  dds::Writer<msg::Control, msg::ControlPubSubType> control_;
  dds::Writer<msg::GameState, msg::GameStatePubSubType> game_state_;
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

/// Sends `frame` as frames first_id.. at 20 Hz from `t0`; the estimates they got.
std::vector<msg::PoseEstimate> play(SolverHarness& h, const std::vector<msg::LandmarkDetection>& frame,
                                    unsigned long long first_id, int count, double t0) {
  for (int k = 0; k < count; ++k) {
    h.send("robot1", first_id + static_cast<unsigned long long>(k), t0 + 0.05 * k, frame);
    std::this_thread::sleep_for(20ms);  // the frames' rate: into a keep-last-1 reader
  }
  test::wait_until(
      [&] {
        for (const auto& e : h.estimates())
          if (e.frame_id() == first_id + static_cast<unsigned long long>(count) - 1) return true;
        return false;
      },
      3s);
  std::vector<msg::PoseEstimate> out;
  for (const auto& e : h.estimates())
    if (e.frame_id() >= first_id && e.frame_id() < first_id + static_cast<unsigned long long>(count))
      out.push_back(e);
  return out;
}

// The GameController drives the solver (game_state, as ilm-gamecontroller publishes it): a robot
// last localized deep in the opponent's half is penalized, carried off and put back on its own
// touch line. The field is point-symmetric: the frames there fit the true pose and its mirror, and
// the mirror is nearer the last pose (an unaided tracker takes it: test_game_reactions). Held
// while penalized, placed from the re-entry poses on unpenalize, the solver takes the own half.
TEST(SolverService, PutBackAfterAPenaltyItTakesItsOwnHalfNotTheMirror) {
  SolverHarness h(test::domain(2));
  ASSERT_TRUE(h.connected() && h.game_connected()) << "no DDS match with ilm-solver within 10 s";
  h.game(msg::GAME_PLAYING, msg::PENALTY_NONE);
  const Pose2 truth{-4.6, -4.5, M_PI / 2.0 - 0.1};  // on the re-entry line, 0.3 m off its point
  const Pose2 mirror{-truth.x, -truth.y, wrap_angle(truth.theta + M_PI)};
  const auto frame = noiseless_frame(truth);
  ASSERT_GT(frame.size(), 5u);
  // Playing in the opponent's half, nearer the mirror than the truth.
  h.set_pose({mirror.x - 1.0, mirror.y * 0.5, mirror.theta});
  std::this_thread::sleep_for(300ms);  // the command's way to the solver: no sample says it arrived
  h.game(msg::GAME_PLAYING, msg::PENALTY_PUSHING);
  std::this_thread::sleep_for(300ms);
  for (const auto& e : play(h, frame, 1, 10, 200.0))
    EXPECT_NE(e.status(), msg::POSE_OK) << "frame " << e.frame_id() << " used while penalized";
  h.game(msg::GAME_PLAYING, msg::PENALTY_NONE);
  std::this_thread::sleep_for(300ms);
  const auto after = play(h, frame, 11, 10, 201.0);
  int ok = 0;
  for (const auto& e : after) {
    if (e.status() != msg::POSE_OK) continue;
    ++ok;
    EXPECT_NEAR(e.pose().x(), truth.x, 1e-6) << "frame " << e.frame_id();
    EXPECT_NEAR(e.pose().y(), truth.y, 1e-6) << "frame " << e.frame_id();
  }
  EXPECT_GE(ok, 8) << "of " << after.size() << " estimates after the robot was put back";
}

// A robot carried across the field without notice, to a spot whose mirror is near where it was:
// the frames from there fit the mirror as well, as if it had only turned, and an unaided tracker
// takes the mirror (the control, without a team). With --team the solver reads its teammates'
// team/pose; robot2 shares a sharp pose on the mirror's spot, so robot1 cannot stand there and
// takes the true pose (Tracker::set_teammates(), TrackerConfig::teammate_clearance).
TEST(SolverService, CarriedAcrossTheFieldItTakesThePoseNotTheMirrorATeammateStandsOn) {
  const int team_domain = test::domain(4);
  SolverHarness control(test::domain(3));
  SolverHarness team(team_domain, {"--team", "team1"});
  dds::Participant participant(team_domain, dds::default_profiles_path(), "test_solver_teammate");
  dds::TeamPosePublisher robot2(participant, "team1", "robot2");
  ASSERT_TRUE(control.connected() && team.connected()) << "no DDS match with ilm-solver within 10 s";
  ASSERT_TRUE(test::wait_until([&] { return robot2.matched() > 0; }, 10s)) << "the solver reads no team/pose";

  // In the own half, 3 m or more from the centre spot, where the camera sees the most landmarks.
  Pose2 truth;
  std::vector<msg::LandmarkDetection> frame;
  for (double x = -5.0; x <= -3.0; x += 0.5)
    for (double y = -3.0; y <= 3.0; y += 1.0)
      for (double theta = -M_PI; theta < M_PI; theta += M_PI / 8.0) {
        auto seen = noiseless_frame({x, y, theta});
        if (seen.size() > frame.size()) frame = std::move(seen), truth = {x, y, theta};
      }
  ASSERT_GT(frame.size(), 7u);
  const Pose2 mirror = mirrored_through_centre(truth);
  std::atomic<bool> sharing{true};
  std::thread share([&] {  // 20 Hz, sharp and fresh: what a tracked teammate's fusion shares
    while (sharing) {
      robot2.publish(dds::now_seconds(), mirror, Eigen::Matrix3d::Identity() * 0.05 * 0.05, true, "ilm");
      std::this_thread::sleep_for(50ms);
    }
  });
  std::this_thread::sleep_for(300ms);
  // Where robot1 was before the carry: 0.6 m from the mirror, facing elsewhere.
  const Pose2 before{mirror.x + 0.6, mirror.y - 0.3, mirror.theta + 1.5};
  const auto near = [](const msg::PoseEstimate& e, const Pose2& p) {
    return std::hypot(e.pose().x() - p.x, e.pose().y() - p.y) < 0.1;
  };
  int control_mirror = 0, team_mirror = 0, team_truth = 0;
  {
    control.set_pose(before);
    team.set_pose(before);
    std::this_thread::sleep_for(300ms);  // the command's way to the solver
    for (int k = 0; k < 40; ++k) {
      const double t = 300.0 + 0.05 * k;
      control.send("robot1", static_cast<unsigned long long>(k + 1), t, frame);
      team.send("robot1", static_cast<unsigned long long>(k + 1), t, frame);
      std::this_thread::sleep_for(25ms);  // 40 Hz into keep-last-1 readers
    }
    test::wait_until([&] { return team.estimates().size() >= 35 && control.estimates().size() >= 35; }, 3s);
  }
  sharing = false;
  share.join();
  for (const auto& e : control.estimates())
    if (e.status() == msg::POSE_OK && near(e, mirror)) ++control_mirror;
  for (const auto& e : team.estimates()) {
    if (e.status() != msg::POSE_OK) continue;
    team_mirror += near(e, mirror) ? 1 : 0;
    team_truth += near(e, truth) ? 1 : 0;
  }
  std::printf(
      "40 frames after the carry: the control took the mirror in %d; with the teammate the mirror in "
      "%d, the true pose in %d\n",
      control_mirror, team_mirror, team_truth);
  EXPECT_GE(control_mirror, 20) << "the control: an unaided solver takes the mirror here";
  EXPECT_EQ(team_mirror, 0) << "a fix on the teammate's spot was taken";
  EXPECT_GE(team_truth, 20) << "the true pose, once the tracker counts as lost and relocalizes";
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
