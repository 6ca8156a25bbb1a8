// The services' sample handlers under random well-typed samples at extreme values, over real DDS on
// loopback: each service runs as its own process (as deployed), the test writes to every topic it
// reads. First a burst where every sample of its robot is invalid: the service's `dropped` counter
// must grow by exactly what it `received`. Then a seeded random burst (extreme_samples.hpp): the
// process stays alive, keeps reporting health, counts at least the invalid samples that reached
// it, takes in no other robot's samples, and afterwards still does its job on current input.
// Each test on its own domain (test::domain, tests/domains.txt).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <thread>

#include "extreme_samples.hpp"
#include "fuzz_budget.hpp"
#include "ilm/gamecontroller/packets.hpp"
#include "ilm_ros_msgs/ilm_ros_msgsPubSubTypes.h"
#include "service_under_fuzz.hpp"
#include "test_domains.hpp"
#include "test_udp_socket.hpp"

// Fast DDS 2.9.1 (Debian's build) deletes its statistics readers through the base class with a
// sized delete, which AddressSanitizer reports as new-delete-type-mismatch when a DataReader is
// deleted. The mismatch is inside the library; every other check stays on.
extern "C" const char* __asan_default_options() {
  return "new_delete_type_mismatch=0";
}

namespace ilm {
namespace {

using namespace std::chrono_literals;
using fuzz::Counters;
using fuzz::Sent;
using fuzz::ServiceUnderFuzz;

constexpr const char* kRobot = "robot1";

std::string source_path(const std::string& relative) {
  return std::string(ILM_SOURCE_DIR) + "/" + relative;
}

template <class Writer>
bool all_matched(const std::vector<Writer*>& writers) {
  for (const Writer* w : writers)
    if (w->matched() == 0) return false;
  return true;
}

/// Spacing between two writes (a rate, not a wait): the services' readers keep 1-10 samples,
/// best effort.
void pace() {
  std::this_thread::sleep_for(2ms);
}

/// Three landmarks of the adult-size field seen from the centre spot facing +x: a frame any solver
/// can answer.
std::vector<msg::LandmarkDetection> plain_frame() {
  std::vector<msg::LandmarkDetection> items(3);
  items[0].type(msg::LANDMARK_X), items[0].x(0.0), items[0].y(0.75), items[0].confidence(1.0);
  items[1].type(msg::LANDMARK_X), items[1].x(0.0), items[1].y(-0.75), items[1].confidence(1.0);
  items[2].type(msg::LANDMARK_T), items[2].x(0.0), items[2].y(3.0), items[2].confidence(1.0);
  return items;
}

/// A `landmarks` or `detections` sample: the two types have the same fields.
template <class Frame>
Frame frame_sample(const std::string& robot, unsigned long long frame, const msg::TimeStamp& stamp,
                   const std::vector<msg::LandmarkDetection>& items) {
  Frame s;
  s.robot_id(robot);
  s.frame_id(frame);
  s.stamp(stamp);
  s.items(items);
  return s;
}

msg::FusedState extreme_fused(std::mt19937& rng, const std::string& robot, double now) {
  msg::FusedState f;
  f.robot_id(robot);
  f.stamp(fuzz::extreme_stamp(rng, now));
  f.pose(fuzz::extreme_pose(rng));
  f.covariance(fuzz::extreme_covariance(rng));
  f.localized(fuzz::chance(rng, 0.7));
  f.last_solver(fuzz::extreme_text(rng));
  f.last_estimate_stamp(fuzz::extreme_stamp(rng, now));
  f.last_frame_id(rng());
  return f;
}

msg::PoseEstimate extreme_estimate(std::mt19937& rng, const std::string& robot, double now,
                                   bool far_ahead = true) {
  msg::PoseEstimate e;
  bool unknown = false;
  e.robot_id(robot);
  e.stamp(fuzz::extreme_stamp(rng, now, far_ahead));
  e.frame_id(rng());
  e.solver(fuzz::extreme_text(rng));
  e.status(fuzz::chance(rng, 0.7) ? msg::POSE_OK : fuzz::extreme_enum<msg::PoseStatus>(rng, 8, unknown));
  e.pose(fuzz::extreme_pose(rng));
  e.covariance(fuzz::extreme_covariance(rng));
  e.mean_error(fuzz::extreme_double(rng));
  e.inliers(static_cast<std::uint32_t>(rng()));
  e.iterations(static_cast<std::uint32_t>(rng()));
  e.solve_time_us(fuzz::extreme_double(rng));
  return e;
}

/// A game_state sample as a broken or hostile ilm-gamecontroller could send: any flags, enumerators
/// in and out of the IDL's range, any penalty. Nothing in it is counted (a game state is no input
/// the health counters cover); the services must take it without dying and keep working.
msg::GameState extreme_game_state(std::mt19937& rng, const std::string& robot, double now) {
  msg::GameState g;
  bool unknown = false;
  g.robot_id(robot);
  g.stamp(fuzz::extreme_stamp(rng, now));
  g.heard(fuzz::chance(rng, 0.9));
  g.gamecontroller_alive(fuzz::chance(rng, 0.9));
  g.packet_age(fuzz::extreme_double(rng));
  g.state(fuzz::extreme_enum<msg::GamePlayState>(rng, 5, unknown));
  g.phase(fuzz::extreme_enum<msg::GamePhase>(rng, 4, unknown));
  g.first_half(fuzz::chance(rng, 0.5));
  g.our_kick_off(fuzz::chance(rng, 0.5));
  g.penalty(fuzz::chance(rng, 0.5) ? msg::PENALTY_NONE
                                   : fuzz::extreme_enum<msg::GamePenalty>(rng, 12, unknown));
  g.penalized(fuzz::chance(rng, 0.5));
  g.secs_till_unpenalised(static_cast<std::uint8_t>(rng()));
  return g;
}

/// Writes `sample` and tallies it: `invalid` says whether the service must drop it.
template <class W, class T>
void send(W& writer, const T& sample, bool own, bool invalid, Sent& sent) {
  if (!writer.write(sample)) {
    ++sent.refused;
    return;
  }
  if (!own) {
    ++sent.other;
  } else {
    ++sent.own;
    if (invalid) ++sent.invalid;
  }
  pace();
}

/// The first burst of each test: `count` samples of its robot, each of which the service must drop,
/// written by `send_one(k, sent)` for k = 1..count at 100 Hz (each one taken before the next).
/// Expects `dropped` to grow by exactly what `received` did; returns the health after the burst
/// (nullopt, a failure, when none came). `what` names the samples and the service in messages.
template <class SendOne>
std::optional<Counters> invalid_burst(const ServiceUnderFuzz& s, int count, const std::string& what,
                                      SendOne send_one) {
  const std::optional<Counters> c0 = s.health_after(dds::now_seconds() - 0.3);
  if (!c0) {
    ADD_FAILURE() << "no health before the burst of " << what;
    return std::nullopt;
  }
  Sent all_invalid;
  for (int k = 1; k <= count; ++k) {
    send_one(k, all_invalid);
    std::this_thread::sleep_for(10ms);  // the rate: 100 Hz, each one taken before the next
  }
  const std::optional<Counters> c1 = s.health_after(dds::now_seconds());
  if (!c1) {
    ADD_FAILURE() << "no health after the burst of " << what;
    return std::nullopt;
  }
  EXPECT_GT(c1->received, c0->received) << "none of the " << what << " arrived";
  EXPECT_EQ(c1->dropped - c0->dropped, c1->received - c0->received)
      << "every one of the " << what << " counted: " << fuzz::describe(all_invalid, *c0, *c1) << "; "
      << c1->detail;
  return c1;
}

// ---- ilm-solver and ilm-amcl: landmarks, fused_state, control (and odometry for aMCL) ----------

void fuzz_solver(const std::string& service, int domain) {
  ServiceUnderFuzz s(
      {test::service_binary(service), "--domain", std::to_string(domain), "--robot-id", kRobot}, domain,
      service);
  dds::Writer<msg::Landmarks, msg::LandmarksPubSubType> frames(s.participant(), "landmarks");
  dds::Writer<msg::FusedState, msg::FusedStatePubSubType> fused(s.participant(), "fused_state");
  dds::Writer<msg::Control, msg::ControlPubSubType> control(s.participant(), "control");
  dds::Writer<msg::Odometry, msg::OdometryPubSubType> odometry(s.participant(), "odometry");
  dds::Writer<msg::GameState, msg::GameStatePubSubType> game(s.participant(), "game_state");
  std::mutex mutex;
  unsigned long long last_answered = 0;
  dds::Reader<msg::PoseEstimate, msg::PoseEstimatePubSubType> estimates(
      s.participant(), "pose_estimate", [&](const msg::PoseEstimate& e, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        last_answered = std::max(last_answered, static_cast<unsigned long long>(e.frame_id()));
      });
  const bool amcl = service == "ilm-amcl";
  ASSERT_TRUE(
      test::wait_until([&] { return frames.matched() > 0 && control.matched() > 0 && s.latest(); }, 15s))
      << service << " did not match within 15 s";

  // Every frame carries an enumerator no IDL defines: each one received is dropped.
  const std::optional<Counters> c1 =
      invalid_burst(s, 30, "malformed frames to " + service, [&](int k, Sent& all_invalid) {
        auto items = plain_frame();
        items[static_cast<std::size_t>(k % 3)].type(static_cast<msg::LandmarkType>(77));
        send(frames,
             frame_sample<msg::Landmarks>(kRobot, static_cast<unsigned long long>(k),
                                          dds::to_stamp(dds::now_seconds()), items),
             true, true, all_invalid);
      });
  ASSERT_TRUE(c1);

  fuzz::Budget budget("handlers." + service, 800, 4.0);
  std::mt19937& rng = budget.rng();
  Sent sent;  // landmarks only: they are what `received` counts
  Sent side;  // the other topics
  unsigned long long frame_id = 100;
  while (budget.next()) {
    const double now = dds::now_seconds();
    bool own = false;
    const std::string robot = fuzz::extreme_robot(rng, kRobot, own);
    const std::size_t topic = fuzz::pick(rng, 22);
    if (topic < 13) {
      fuzz::DetectionItems items = fuzz::extreme_items(rng);
      send(frames,
           frame_sample<msg::Landmarks>(robot, ++frame_id, fuzz::extreme_stamp(rng, now), items.items), own,
           items.unknown_type, sent);
    } else if (topic < 16) {
      send(fused, extreme_fused(rng, robot, now), own, false, side);
    } else if (topic < 18) {
      send(control, fuzz::extreme_control(rng, robot, now), own, false, side);
    } else if (topic < 20) {
      send(game, extreme_game_state(rng, robot, now), own, false, side);  // holds and placements
    } else if (amcl) {
      send(odometry, fuzz::extreme_odometry(rng, robot, now), own, false, side);
    }
  }
  const std::optional<Counters> c2 = s.health_after(dds::now_seconds());
  ASSERT_TRUE(c2) << service << " stopped reporting health after the random samples";
  ASSERT_TRUE(s.child().running()) << service << " died";
  budget.report(fuzz::describe(sent, *c1, *c2) + "; " + std::to_string(side.own + side.other) +
                " fused_state/control/game_state/odometry samples");
  // aMCL's `dropped` also counts malformed odometry, which `received` does not.
  EXPECT_EQ(fuzz::check_counts(*c1, *c2, sent, /*dropped_at_most_received=*/!amcl), "");

  // Still answering: current frames (after at most FrameTimeline's 10 off its timeline) are solved.
  const unsigned long long first = frame_id + 1;
  ASSERT_TRUE(test::wait_until(
      [&] {
        frames.write(frame_sample<msg::Landmarks>(kRobot, ++frame_id, dds::to_stamp(dds::now_seconds()),
                                                  plain_frame()));
        std::lock_guard<std::mutex> lock(mutex);
        return last_answered >= first;
      },
      10s))
      << service << " answers no current frame after the fuzz";
}

TEST(FuzzHandlers, SolverCountsRejectsAndKeepsSolving) {
  fuzz_solver("ilm-solver", test::domain(2));
}

TEST(FuzzHandlers, AmclCountsRejectsAndKeepsSolving) {
  fuzz_solver("ilm-amcl", test::domain(3));
}

// ---- ilm-perception: detections ----------------------------------------------------------------

/// ilm-perception as a process, the test's `detections` writer, and the newest frame_id the
/// process published on `landmarks`.
struct PerceptionUnderFuzz {
  explicit PerceptionUnderFuzz(int domain)
      : s({test::service_binary("ilm-perception"), "--domain", std::to_string(domain), "--robot-id", kRobot},
          domain, "ilm-perception"),
        detections(s.participant(), "detections"),
        out(s.participant(), "landmarks", [this](const msg::Landmarks& l, const dds::fdds::SampleInfo&) {
          last_published = l.frame_id();
        }) {}
  bool matched() const { return detections.matched() > 0 && out.matched() > 0; }

  ServiceUnderFuzz s;
  dds::Writer<msg::Detections, msg::DetectionsPubSubType> detections;
  std::atomic<unsigned long long> last_published{0};
  dds::Reader<msg::Landmarks, msg::LandmarksPubSubType> out;  // last: destroyed first
};

TEST(FuzzHandlers, PerceptionCountsRejectsAndKeepsFiltering) {
  PerceptionUnderFuzz p(test::domain(1));
  ServiceUnderFuzz& s = p.s;
  ASSERT_TRUE(test::wait_until([&] { return p.matched() && s.latest(); }, 15s));

  // One NaN detection per frame: each frame received drops exactly one detection.
  const std::optional<Counters> c1 =
      invalid_burst(s, 30, "frames with a NaN detection to ilm-perception", [&](int k, Sent& all_invalid) {
        auto items = plain_frame();
        items[static_cast<std::size_t>(k % 3)].x(std::nan(""));
        send(p.detections,
             frame_sample<msg::Detections>(kRobot, static_cast<unsigned long long>(k),
                                           dds::to_stamp(dds::now_seconds()), items),
             true, true, all_invalid);
      });
  ASSERT_TRUE(c1);

  fuzz::Budget budget("handlers.ilm-perception", 800, 4.0);
  std::mt19937& rng = budget.rng();
  Sent sent;
  unsigned long long id = 100;
  while (budget.next()) {
    bool own = false;
    const std::string robot = fuzz::extreme_robot(rng, kRobot, own);
    fuzz::DetectionItems items = fuzz::extreme_items(rng);
    // A malformed detection is dropped from an accepted frame, and a frame out of order whole:
    // either way at least one drop is counted.
    send(p.detections,
         frame_sample<msg::Detections>(robot, ++id, fuzz::extreme_stamp(rng, dds::now_seconds(), false),
                                       items.items),
         own, items.malformed, sent);
  }
  const std::optional<Counters> c2 = s.health_after(dds::now_seconds());
  ASSERT_TRUE(c2) << "ilm-perception stopped reporting health";
  ASSERT_TRUE(s.child().running()) << "ilm-perception died";
  budget.report(fuzz::describe(sent, *c1, *c2) + "; " + c2->detail);
  // `dropped` counts detections and frames, so it may exceed the frames received.
  EXPECT_EQ(fuzz::check_counts(*c1, *c2, sent, /*dropped_at_most_received=*/false), "");

  // Still filtering: a current, clean frame comes out on `landmarks`.
  const unsigned long long first = id + 1;
  EXPECT_TRUE(test::wait_until(
      [&] {
        p.detections.write(
            frame_sample<msg::Detections>(kRobot, ++id, dds::to_stamp(dds::now_seconds()), plain_frame()));
        return p.last_published >= first;
      },
      5s))
      << "ilm-perception publishes no current frame after the fuzz: " << s.latest()->detail;
}

// ---- ilm-perception: camera_detections ---------------------------------------------------------

/// ilm-perception without a robot file (so head-angle frames are refused too) under camera frames:
/// whole frames with an empty or absurd model, non-finite poses, head angles; pixels NaN, outside
/// the image, of unknown types, with bad confidences.
TEST(FuzzHandlers, PerceptionCountsMalformedCameraFramesAndKeepsProjecting) {
  constexpr int kDomain = test::domain(6);
  ServiceUnderFuzz s(
      {test::service_binary("ilm-perception"), "--domain", std::to_string(kDomain), "--robot-id", kRobot},
      kDomain, "ilm-perception");
  dds::Writer<msg::CameraDetections, msg::CameraDetectionsPubSubType> camera(s.participant(),
                                                                             "camera_detections");
  std::atomic<unsigned long long> last_published{0};
  dds::Reader<msg::Landmarks, msg::LandmarksPubSubType> out(
      s.participant(), "landmarks",
      [&](const msg::Landmarks& l, const dds::fdds::SampleInfo&) { last_published = l.frame_id(); });
  ASSERT_TRUE(test::wait_until([&] { return camera.matched() > 0 && out.matched() > 0 && s.latest(); }, 15s));

  // A NaN focal length in every frame: each frame received is dropped once, whole.
  const std::optional<Counters> c1 = invalid_burst(
      s, 30, "camera frames with a NaN focal length to ilm-perception", [&](int k, Sent& all_invalid) {
        msg::CameraDetections c = fuzz::plain_camera_frame(kRobot, static_cast<unsigned long long>(k),
                                                           dds::to_stamp(dds::now_seconds()));
        c.camera().fx(std::nan(""));
        send(camera, c, true, true, all_invalid);
      });
  ASSERT_TRUE(c1);

  fuzz::Budget budget("handlers.ilm-perception.camera", 800, 4.0);
  std::mt19937& rng = budget.rng();
  Sent sent;
  unsigned long long id = 100;
  while (budget.next()) {
    bool own = false;
    const std::string robot = fuzz::extreme_robot(rng, kRobot, own);
    const fuzz::CameraFrameSample c = fuzz::extreme_camera_frame(
        rng, robot, ++id, fuzz::extreme_stamp(rng, dds::now_seconds(), /*far_ahead=*/false));
    send(camera, c.sample, own, c.malformed, sent);
  }
  const std::optional<Counters> c2 = s.health_after(dds::now_seconds());
  ASSERT_TRUE(c2) << "ilm-perception stopped reporting health";
  ASSERT_TRUE(s.child().running()) << "ilm-perception died";
  budget.report(fuzz::describe(sent, *c1, *c2) + "; " + c2->detail);
  // `dropped` counts pixels and frames, so it may exceed the frames received.
  EXPECT_EQ(fuzz::check_counts(*c1, *c2, sent, /*dropped_at_most_received=*/false), "");

  // Still projecting: a current, plain camera frame comes out on `landmarks`.
  const unsigned long long first = id + 1;
  EXPECT_TRUE(test::wait_until(
      [&] {
        camera.write(fuzz::plain_camera_frame(kRobot, ++id, dds::to_stamp(dds::now_seconds())));
        return last_published >= first;
      },
      5s))
      << "ilm-perception publishes no current camera frame after the fuzz: " << s.latest()->detail;
}

// ---- ilm-fusion: odometry, pose_estimate, control -------------------------------------------

TEST(FuzzHandlers, FusionCountsRejectsAndKeepsFusing) {
  constexpr int kDomain = test::domain(4);
  ServiceUnderFuzz s({test::service_binary("ilm-fusion"), "--domain", std::to_string(kDomain), "--robot-id",
                      kRobot, "--config", source_path("config/localizer/ilm.yaml"), "--state-file", ""},
                     kDomain, "ilm-fusion");
  dds::Writer<msg::Odometry, msg::OdometryPubSubType> odometry(s.participant(), "odometry");
  dds::Writer<msg::PoseEstimate, msg::PoseEstimatePubSubType> estimates(s.participant(), "pose_estimate");
  dds::Writer<msg::Control, msg::ControlPubSubType> control(s.participant(), "control");
  dds::Writer<msg::GameState, msg::GameStatePubSubType> game(s.participant(), "game_state");
  std::atomic<double> last_state{0.0};
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused(
      s.participant(), "fused_state",
      [&](const msg::FusedState&, const dds::fdds::SampleInfo&) { last_state = dds::now_seconds(); });
  ASSERT_TRUE(test::wait_until(
      [&] { return odometry.matched() > 0 && estimates.matched() > 0 && fused.matched() > 0 && s.latest(); },
      15s));

  // NaN velocities and POSE_OK estimates with a NaN pose: each one received is dropped.
  std::mt19937 plain_rng(1);
  const std::optional<Counters> c1 =
      invalid_burst(s, 20, "NaN odometry and estimates to ilm-fusion", [&](int, Sent& all_invalid) {
        msg::Odometry o = fuzz::extreme_odometry(plain_rng, kRobot, dds::now_seconds());
        o.stamp(dds::to_stamp(dds::now_seconds()));
        o.v_forward(std::nan(""));
        send(odometry, o, true, true, all_invalid);
        msg::PoseEstimate e;
        e.robot_id(kRobot);
        e.stamp(dds::to_stamp(dds::now_seconds()));
        e.status(msg::POSE_OK);
        e.pose(fuzz::extreme_pose(plain_rng));
        e.pose().theta(std::nan(""));
        e.covariance({0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01});
        send(estimates, e, true, true, all_invalid);
      });
  ASSERT_TRUE(c1);

  fuzz::Budget budget("handlers.ilm-fusion", 800, 4.0);
  std::mt19937& rng = budget.rng();
  Sent sent;
  while (budget.next()) {
    const double now = dds::now_seconds();
    bool own = false;
    const std::string robot = fuzz::extreme_robot(rng, kRobot, own);
    if (fuzz::chance(rng, 0.6)) {
      const msg::Odometry o = fuzz::extreme_odometry(rng, robot, now, /*far_ahead=*/false);
      send(odometry, o, own, !fuzz::velocities_finite(o), sent);
    } else {
      const msg::PoseEstimate e = extreme_estimate(rng, robot, now, /*far_ahead=*/false);
      send(estimates, e, own, e.status() == msg::POSE_OK && !fuzz::is_finite(e.pose()), sent);
    }
  }
  const std::optional<Counters> c2 = s.health_after(dds::now_seconds());
  ASSERT_TRUE(c2) << "ilm-fusion stopped reporting health";
  ASSERT_TRUE(s.child().running()) << "ilm-fusion died";
  budget.report(fuzz::describe(sent, *c1, *c2) + "; " + c2->detail);
  EXPECT_EQ(fuzz::check_counts(*c1, *c2, sent), "");

  // Commands at extreme values (fusion counts only the ones it applies, so no bound here).
  for (int k = 0; k < 100; ++k) {
    bool own = false;
    const std::string robot = fuzz::extreme_robot(rng, kRobot, own);
    control.write(fuzz::extreme_control(rng, robot, dds::now_seconds()));
    pace();
  }
  ASSERT_TRUE(s.health_after(dds::now_seconds())) << "ilm-fusion stopped reporting health after the commands";
  ASSERT_TRUE(s.child().running()) << "ilm-fusion died on a command";
  // Game states at extreme values: holds and placements in any order.
  for (int k = 0; k < 100; ++k) {
    bool own = false;
    const std::string robot = fuzz::extreme_robot(rng, kRobot, own);
    game.write(extreme_game_state(rng, robot, dds::now_seconds()));
    pace();
  }
  ASSERT_TRUE(s.health_after(dds::now_seconds()))
      << "ilm-fusion stopped reporting health after the game states";
  ASSERT_TRUE(s.child().running()) << "ilm-fusion died on a game state";

  // Still fusing: current odometry gives a fused state.
  const double after = dds::now_seconds();
  EXPECT_TRUE(test::wait_until(
      [&] {
        msg::Odometry o;
        o.robot_id(kRobot);
        o.stamp(dds::to_stamp(dds::now_seconds()));
        o.v_forward(0.1);
        odometry.write(o);
        return last_state > after;
      },
      5s))
      << "ilm-fusion publishes no fused state for current odometry after the fuzz: " << s.latest()->detail;
}

// ---- ilm-gamecontroller: fused_state ---------------------------------------------------------

TEST(FuzzHandlers, GameControllerCountsBadPosesAndKeepsReturningTheGoodOne) {
  constexpr int kDomain = test::domain(7);
  test::LoopbackUdp controller;  // plays the GameController; return packets come back to it
  ServiceUnderFuzz s(
      {test::service_binary("ilm-gamecontroller"), "--domain", std::to_string(kDomain), "--robot-id", kRobot,
       "--team", "7", "--player", "3", "--listen-address", "127.0.0.1", "--port",
       std::to_string(test::game_port(kDomain)), "--return-port", std::to_string(controller.port())},
      kDomain, "ilm-gamecontroller");
  dds::Writer<msg::FusedState, msg::FusedStatePubSubType> fused(s.participant(), "fused_state");
  ASSERT_TRUE(test::wait_until([&] { return fused.matched() > 0 && s.latest(); }, 15s));

  // Poses that are no pose (NaN, or 1000 km off the field): each one received is dropped.
  std::mt19937 plain_rng(2);
  const std::optional<Counters> c1 =
      invalid_burst(s, 30, "non-finite fused poses to ilm-gamecontroller", [&](int k, Sent& all_invalid) {
        msg::FusedState f = extreme_fused(plain_rng, kRobot, dds::now_seconds());
        if (k % 2 == 0)
          f.pose().y(std::nan(""));
        else
          f.pose().x(1e6);
        send(fused, f, true, true, all_invalid);
      });
  ASSERT_TRUE(c1);

  fuzz::Budget budget("handlers.ilm-gamecontroller", 800, 4.0);
  std::mt19937& rng = budget.rng();
  Sent sent;
  while (budget.next()) {
    bool own = false;
    const std::string robot = fuzz::extreme_robot(rng, kRobot, own);
    const msg::FusedState f = extreme_fused(rng, robot, dds::now_seconds());
    const bool usable = fuzz::is_finite(f.pose()) && std::hypot(f.pose().x(), f.pose().y()) <= 100.0;
    send(fused, f, own, !usable, sent);
  }
  const std::optional<Counters> c2 = s.health_after(dds::now_seconds());
  ASSERT_TRUE(c2) << "ilm-gamecontroller stopped reporting health";
  ASSERT_TRUE(s.child().running()) << "ilm-gamecontroller died";
  budget.report(fuzz::describe(sent, *c1, *c2) + "; " + c2->detail);
  EXPECT_EQ(fuzz::check_counts(*c1, *c2, sent), "");

  // Still doing its job: once the GameController is heard, the return packets carry a current pose.
  gamecontroller::GameControlData game;
  game.teams[0].team_number = 7;
  game.teams[1].team_number = 12;
  const std::vector<std::uint8_t> packet = gamecontroller::encode(game);
  msg::FusedState good;
  good.robot_id(kRobot);
  good.pose().x(2.5);
  good.pose().y(-1.0);
  EXPECT_TRUE(test::wait_until(
      [&] {
        controller.send(test::game_port(kDomain), packet);
        good.stamp(dds::to_stamp(dds::now_seconds()));
        fused.write(good);
        const auto bytes = controller.receive(200ms);
        const auto r = bytes ? gamecontroller::decode_return(bytes->data(), bytes->size()) : std::nullopt;
        return r && r->pose[0] == 2500.0f && r->pose[1] == -1000.0f;
      },
      6s))
      << "no return packet with the current pose after the fuzz: " << s.latest()->detail;
}

// ---- ilm-monitor: every topic ---------------------------------------------------------------

/// The monitor publishes no health: its report counts what it skipped. Every landmarks frame,
/// odometry sample, fused state and ground truth of its robot sent here is malformed (an unknown
/// enumerator or a NaN), so `malformed_samples` must be exactly the sum of those topics' counts;
/// detections, pose estimates and health samples at extreme values only must not break it.
TEST(FuzzHandlers, MonitorCountsMalformedSamplesAndWritesItsReport) {
  constexpr int kDomain = test::domain(5);
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("ilm_fuzz_monitor_" + std::to_string(getpid()));
  std::filesystem::remove_all(out);
  ServiceUnderFuzz s({test::service_binary("ilm-monitor"), "--domain", std::to_string(kDomain), "--robot-id",
                      kRobot, "--out", out.string(), "--no-live"},
                     kDomain, "ilm-monitor");
  dds::Participant& p = s.participant();
  dds::Writer<msg::Detections, msg::DetectionsPubSubType> detections(p, "detections");
  dds::Writer<msg::Landmarks, msg::LandmarksPubSubType> frames(p, "landmarks");
  dds::Writer<msg::Odometry, msg::OdometryPubSubType> odometry(p, "odometry");
  dds::Writer<msg::PoseEstimate, msg::PoseEstimatePubSubType> estimates(p, "pose_estimate");
  dds::Writer<msg::FusedState, msg::FusedStatePubSubType> fused(p, "fused_state");
  dds::Writer<msg::GroundTruth, msg::GroundTruthPubSubType> truth(p, "sim/ground_truth");
  dds::Writer<msg::Health, msg::HealthPubSubType> health(p, "health");
  ASSERT_TRUE(test::wait_until(
      [&] {
        return detections.matched() > 0 && frames.matched() > 0 && odometry.matched() > 0 &&
               estimates.matched() > 0 && fused.matched() > 0 && truth.matched() > 0 && health.matched() > 0;
      },
      15s));

  fuzz::Budget budget("handlers.ilm-monitor", 1000, 4.0);
  std::mt19937& rng = budget.rng();
  Sent malformed, other;
  unsigned long long id = 0;
  const double nan = std::nan("");
  while (budget.next()) {
    const double now = dds::now_seconds();
    bool own = false;
    const std::string robot = fuzz::extreme_robot(rng, kRobot, own);
    switch (fuzz::pick(rng, 7)) {
      case 0: {
        fuzz::DetectionItems items = fuzz::extreme_items(rng);
        if (items.items.empty()) items.items = plain_frame();
        if (!items.unknown_type) items.items[0].y(nan);
        send(frames, frame_sample<msg::Landmarks>(robot, ++id, fuzz::extreme_stamp(rng, now), items.items),
             own, true, malformed);
        break;
      }
      case 1: {
        msg::Odometry o = fuzz::extreme_odometry(rng, robot, now);
        o.yaw_rate(nan);
        send(odometry, o, own, true, malformed);
        break;
      }
      case 2: {
        msg::FusedState f = extreme_fused(rng, robot, now);
        f.pose().x(nan);
        send(fused, f, own, true, malformed);
        break;
      }
      case 3: {
        msg::GroundTruth g;
        g.robot_id(robot);
        g.stamp(fuzz::extreme_stamp(rng, now));
        g.pose(fuzz::extreme_pose(rng));
        g.pose().theta(nan);
        send(truth, g, own, true, malformed);
        break;
      }
      case 4: {
        msg::Detections d;
        d.robot_id(robot);
        d.frame_id(fuzz::chance(rng, 0.5) ? ++id : rng());
        d.stamp(fuzz::extreme_stamp(rng, now));
        d.items(fuzz::extreme_items(rng).items);
        send(detections, d, own, false, other);
        break;
      }
      case 5:
        send(estimates, extreme_estimate(rng, robot, now), own, false, other);
        break;
      default: {
        bool unknown = false;
        msg::Health h;
        h.process(fuzz::chance(rng, 0.5) ? "ilm-solver" : fuzz::extreme_text(rng));
        h.robot_id(robot);
        h.stamp(fuzz::extreme_stamp(rng, now));
        h.state(fuzz::extreme_enum<msg::HealthState>(rng, 5, unknown));
        h.detail(std::string(fuzz::pick(rng, 257), 'd'));
        h.received(rng() * 0x100000001ull);
        h.published(fuzz::chance(rng, 0.5) ? 0 : ~0ull);
        h.dropped(rng());
        send(health, h, own, false, other);
      }
    }
  }
  // The last samples in flight, then alive: an absence (no crash), which no condition can wait for.
  std::this_thread::sleep_for(500ms);
  ASSERT_TRUE(s.child().running()) << "ilm-monitor died";
  s.child().signal(SIGTERM);
  const std::optional<int> status = s.child().wait_for_exit(20s);
  ASSERT_TRUE(status) << "ilm-monitor did not stop within 20 s of SIGTERM";
  ASSERT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << "ilm-monitor ended with status " << *status;
  std::ifstream in(out / "report.json");
  ASSERT_TRUE(in) << "no report.json in " << out;
  const nlohmann::json report = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  ASSERT_FALSE(report.is_discarded()) << "report.json is not JSON";
  const auto count = [&](const char* topic) { return report["counts"].value(topic, 0ull); };
  const unsigned long long received =
      count("landmarks") + count("odometry") + count("fused_state") + count("sim/ground_truth");
  budget.report(std::to_string(malformed.own) + " malformed samples of its robot sent, " +
                std::to_string(received) + " received, " + report["malformed_samples"].dump() +
                " counted malformed; " + std::to_string(other.own + other.other) + " others, " +
                std::to_string(malformed.refused + other.refused) + " refused by the writer");
  EXPECT_GT(received, 0u);
  EXPECT_LE(received, malformed.own);
  EXPECT_EQ(report.value("malformed_samples", 0ull), received) << "every malformed sample counted";
  std::filesystem::remove_all(out);
}

// ---- What the fuzz found ---------------------------------------------------------------------

/// One frame stamped far ahead (2038) raised DetectionFilter's newest time for good: every later,
/// current frame was stale, and perception published nothing more until restarted. Now it follows
/// the current frames again once they span more than the filter's max_age (1 s).
TEST(FuzzHandlers, PerceptionRecoversFromOneFrameStampedFarAhead) {
  PerceptionUnderFuzz p(test::domain(0));
  ASSERT_TRUE(test::wait_until([&] { return p.matched(); }, 15s));
  unsigned long long id = 0;
  const auto send_frame = [&](const msg::TimeStamp& stamp) {
    p.detections.write(frame_sample<msg::Detections>(kRobot, ++id, stamp, plain_frame()));
  };
  ASSERT_TRUE(test::wait_until(
      [&] {
        send_frame(dds::to_stamp(dds::now_seconds()));
        return p.last_published > 0;
      },
      5s));
  msg::TimeStamp far_ahead;
  far_ahead.sec(std::numeric_limits<std::int32_t>::max());
  send_frame(far_ahead);
  // A spacing: the far-ahead frame is taken before a current one replaces it (keep last 1); it gets
  // no answer to wait for.
  std::this_thread::sleep_for(100ms);
  const unsigned long long first = id + 1;
  EXPECT_TRUE(test::wait_until(
      [&] {
        send_frame(dds::to_stamp(dds::now_seconds()));
        return p.last_published >= first;
      },
      5s))
      << "no current frame published after one stamped " << far_ahead.sec() << " s";
}

// ---- ilm-ros-bridge: the ROS 2 inputs and fused_state -------------------------------------------

namespace ros_fuzz {

using MarkingArray = soccer_vision_3d_msgs::msg::dds_::MarkingArray_;
using GoalpostArray = soccer_vision_3d_msgs::msg::dds_::GoalpostArray_;
using RosOdometry = nav_msgs::msg::dds_::Odometry_;
using PoseStamped = geometry_msgs::msg::dds_::PoseWithCovarianceStamped_;

// The bridge's documented limits (docs/ros.md), restated here: what a ROS sample must meet.
constexpr double kMaxCoordinate = 20.0, kMaxSpeed = 5.0, kMaxYawRate = 20.0;

bool stamp_ok(const builtin_interfaces::msg::dds_::Time_& t) {
  return t.sec() >= 0 && t.nanosec() < 1000000000u;
}
bool coordinate_ok(double v) {
  return std::isfinite(v) && std::abs(v) <= kMaxCoordinate;
}
bool confidence_ok(float c) {
  return c == -1.0f || (c > 0.0f && c <= 1.0f);
}
float extreme_confidence(std::mt19937& rng) {
  static const std::vector<float> odd = {-1.0f, 0.0f, -0.5f, 1.5f, std::nanf(""), 1e30f, -1e30f};
  return fuzz::chance(rng, 0.7) ? std::uniform_real_distribution<float>(0.01f, 1.0f)(rng)
                                : fuzz::pick_from(rng, odd);
}
std::string extreme_frame(std::mt19937& rng, const std::string& right) {
  static const std::vector<std::string> others = {"", "camera_optical_frame", "odom", std::string(300, 'f'),
                                                  "\xff"};
  return fuzz::chance(rng, 0.8) ? right : fuzz::pick_from(rng, others);
}
builtin_interfaces::msg::dds_::Time_ extreme_ros_stamp(std::mt19937& rng, double now) {
  const msg::TimeStamp s = fuzz::extreme_stamp(rng, now);
  builtin_interfaces::msg::dds_::Time_ t;
  t.sec(s.sec());
  t.nanosec(s.nanosec());
  return t;
}

/// A MarkingArray as a buggy vision could send; `invalid` when the bridge must drop something of it.
MarkingArray extreme_markings(std::mt19937& rng, double now, bool& invalid) {
  MarkingArray m;
  m.header().stamp(extreme_ros_stamp(rng, now));
  m.header().frame_id(extreme_frame(rng, "base_footprint"));
  const std::size_t n = fuzz::pick(rng, 12);
  bool item_invalid = false;
  for (std::size_t i = 0; i < n; ++i) {
    soccer_vision_3d_msgs::msg::dds_::MarkingIntersection_ item;
    item.center().x(fuzz::mostly_plausible(rng, -6.0, 6.0));
    item.center().y(fuzz::mostly_plausible(rng, -6.0, 6.0));
    item.center().z(fuzz::extreme_double(rng));  // z is not used
    item.num_rays(fuzz::chance(rng, 0.8) ? static_cast<std::int32_t>(2 + fuzz::pick(rng, 3))
                                         : static_cast<std::int32_t>(rng()));
    item.rays().resize(fuzz::pick(rng, 5));
    item.confidence().confidence(extreme_confidence(rng));
    item_invalid = item_invalid || item.num_rays() < 2 || item.num_rays() > 4 ||
                   !coordinate_ok(item.center().x()) || !coordinate_ok(item.center().y()) ||
                   !confidence_ok(item.confidence().confidence());
    m.intersections().push_back(item);
  }
  m.segments().resize(fuzz::pick(rng, 3));
  m.ellipses().resize(fuzz::pick(rng, 2));
  const bool frame_wrong = !m.header().frame_id().empty() && m.header().frame_id() != "base_footprint";
  invalid = n > 0 && (frame_wrong || !stamp_ok(m.header().stamp()) || item_invalid);
  return m;
}

GoalpostArray extreme_goalposts(std::mt19937& rng, double now, bool& invalid) {
  GoalpostArray g;
  g.header().stamp(extreme_ros_stamp(rng, now));
  g.header().frame_id(extreme_frame(rng, "base_footprint"));
  const std::size_t n = fuzz::pick(rng, 4);
  bool item_invalid = false;
  for (std::size_t i = 0; i < n; ++i) {
    soccer_vision_3d_msgs::msg::dds_::Goalpost_ post;
    post.bb().center().position().x(fuzz::mostly_plausible(rng, -6.0, 6.0));
    post.bb().center().position().y(fuzz::mostly_plausible(rng, -6.0, 6.0));
    post.bb().size().z(fuzz::extreme_double(rng));
    post.attributes().side(static_cast<std::uint8_t>(rng()));
    post.confidence().confidence(extreme_confidence(rng));
    item_invalid = item_invalid || !coordinate_ok(post.bb().center().position().x()) ||
                   !coordinate_ok(post.bb().center().position().y()) ||
                   !confidence_ok(post.confidence().confidence());
    g.posts().push_back(post);
  }
  const bool frame_wrong = !g.header().frame_id().empty() && g.header().frame_id() != "base_footprint";
  invalid = n > 0 && (frame_wrong || !stamp_ok(g.header().stamp()) || item_invalid);
  return g;
}

RosOdometry extreme_ros_odometry(std::mt19937& rng, double now, bool& invalid) {
  RosOdometry o;
  o.header().stamp(extreme_ros_stamp(rng, now));
  o.header().frame_id(extreme_frame(rng, "odom"));
  o.pose().pose().position().x(fuzz::extreme_double(rng));
  o.pose().pose().orientation().w(fuzz::extreme_double(rng));
  o.twist().twist().linear().x(fuzz::mostly_plausible(rng, -1.0, 1.0));
  o.twist().twist().linear().y(fuzz::mostly_plausible(rng, -1.0, 1.0));
  o.twist().twist().angular().z(fuzz::mostly_plausible(rng, -2.0, 2.0));
  const auto& t = o.twist().twist();
  const auto speed_ok = [](double v, double limit) { return std::isfinite(v) && std::abs(v) <= limit; };
  invalid = !speed_ok(t.linear().x(), kMaxSpeed) || !speed_ok(t.linear().y(), kMaxSpeed) ||
            !speed_ok(t.angular().z(), kMaxYawRate) || !stamp_ok(o.header().stamp());
  return o;
}

PoseStamped extreme_initial_pose(std::mt19937& rng, double now, bool& invalid) {
  PoseStamped p;
  p.header().stamp(extreme_ros_stamp(rng, now));
  p.header().frame_id(extreme_frame(rng, "map"));
  auto& pose = p.pose().pose();
  pose.position().x(fuzz::mostly_plausible(rng, -4.0, 4.0));
  pose.position().y(fuzz::mostly_plausible(rng, -3.0, 3.0));
  pose.position().z(fuzz::chance(rng, 0.9) ? 0.0 : fuzz::extreme_double(rng));
  const double yaw = fuzz::mostly_plausible(rng, -3.0, 3.0);
  // Now and then a zero quaternion, which is no rotation at all.
  const bool zero = fuzz::chance(rng, 0.05);
  pose.orientation().z(zero ? 0.0 : std::sin(yaw / 2));
  pose.orientation().w(zero ? 0.0 : std::cos(yaw / 2));
  const auto& q = pose.orientation();
  const double norm2 = q.x() * q.x() + q.y() * q.y() + q.z() * q.z() + q.w() * q.w();
  const bool frame_ok = p.header().frame_id().empty() || p.header().frame_id() == "map";
  invalid = !frame_ok || !std::isfinite(pose.position().z()) || !coordinate_ok(pose.position().x()) ||
            !coordinate_ok(pose.position().y()) || !std::isfinite(yaw) || !(norm2 > 1e-12);
  return p;
}

}  // namespace ros_fuzz

TEST(FuzzHandlers, RosBridgeCountsMalformedRosSamplesAndKeepsBridging) {
  using namespace ros_fuzz;
  constexpr int kDomain = test::domain(8);
  ServiceUnderFuzz s(
      {test::service_binary("ilm-ros-bridge"), "--domain", std::to_string(kDomain), "--robot-id", kRobot},
      kDomain, "ilm-ros-bridge");
  dds::Participant& p = s.participant();
  dds::Writer<MarkingArray, soccer_vision_3d_msgs::msg::dds_::MarkingArray_PubSubType> markings(
      p, "rt/vision/markings", "ros/vision/markings");
  dds::Writer<GoalpostArray, soccer_vision_3d_msgs::msg::dds_::GoalpostArray_PubSubType> goalposts(
      p, "rt/vision/goalposts", "ros/vision/goalposts");
  dds::Writer<RosOdometry, nav_msgs::msg::dds_::Odometry_PubSubType> odometry(p, "rt/odom", "ros/odom");
  dds::Writer<PoseStamped, geometry_msgs::msg::dds_::PoseWithCovarianceStamped_PubSubType> initial_pose(
      p, "rt/initialpose", "ros/initialpose");
  dds::Writer<msg::FusedState, msg::FusedStatePubSubType> fused(p, "fused_state");
  std::atomic<unsigned long long> detections_out{0}, poses_out{0};
  dds::Reader<msg::Detections, msg::DetectionsPubSubType> detections(
      p, "detections", [&](const msg::Detections&, const dds::fdds::SampleInfo&) { ++detections_out; });
  dds::Reader<PoseStamped, geometry_msgs::msg::dds_::PoseWithCovarianceStamped_PubSubType> poses(
      p, "rt/ilm/pose", [&](const PoseStamped&, const dds::fdds::SampleInfo&) { ++poses_out; },
      dds::ReaderOptions{"ros/ilm/pose", "", 0, ""});
  ASSERT_TRUE(test::wait_until(
      [&] {
        return markings.matched() > 0 && goalposts.matched() > 0 && odometry.matched() > 0 &&
               initial_pose.matched() > 0 && fused.matched() > 0 && detections.matched() > 0 &&
               poses.matched() > 0 && s.latest();
      },
      15s))
      << "ilm-ros-bridge did not match within 15 s";

  // Every marking sample holds one intersection of 9 rays: each one received drops one item.
  const std::optional<Counters> c1 = invalid_burst(
      s, 30, "markings with a 9-ray intersection to ilm-ros-bridge", [&](int, Sent& all_invalid) {
        MarkingArray m;
        m.header().frame_id("base_footprint");
        m.header().stamp().sec(static_cast<std::int32_t>(dds::now_seconds()));
        soccer_vision_3d_msgs::msg::dds_::MarkingIntersection_ item;
        item.center().x(1.0);
        item.num_rays(9);
        m.intersections().push_back(item);
        send(markings, m, true, true, all_invalid);
      });
  ASSERT_TRUE(c1);

  fuzz::Budget budget("handlers.ilm-ros-bridge", 800, 4.0);
  std::mt19937& rng = budget.rng();
  Sent sent;
  Sent poses_sent;  // /initialpose: own = valid ones here
  while (budget.next()) {
    const double now = dds::now_seconds();
    bool invalid = false;
    switch (fuzz::pick(rng, 10)) {
      case 0:
      case 1:
      case 2: {
        const auto sample = extreme_markings(rng, now, invalid);  // sets invalid: before send() reads it
        send(markings, sample, true, invalid, sent);
      } break;
      case 3: {
        const auto sample = extreme_goalposts(rng, now, invalid);  // sets invalid: before send() reads it
        send(goalposts, sample, true, invalid, sent);
      } break;
      case 4:
      case 5:
      case 6: {
        const auto sample = extreme_ros_odometry(rng, now, invalid);  // sets invalid: before send() reads it
        send(odometry, sample, true, invalid, sent);
      } break;
      case 7: {
        const auto sample = extreme_initial_pose(rng, now, invalid);  // sets invalid: before send() reads it
        send(initial_pose, sample, true, invalid, sent);
        ++(invalid ? poses_sent.invalid : poses_sent.own);
      } break;
      default: {
        bool own = false;
        const msg::FusedState f = extreme_fused(rng, fuzz::extreme_robot(rng, kRobot, own), now);
        const auto& c = f.covariance();
        invalid = !fuzz::is_finite(f.pose()) ||
                  !std::all_of(c.begin(), c.end(), [](double v) { return std::isfinite(v); }) ||
                  f.stamp().sec() < 0 || f.stamp().nanosec() >= 1000000000u;
        send(fused, f, own, invalid, sent);
      }
    }
  }
  const std::optional<Counters> c2 = s.health_after(dds::now_seconds());
  ASSERT_TRUE(c2) << "ilm-ros-bridge stopped reporting health";
  ASSERT_TRUE(s.child().running()) << "ilm-ros-bridge died";
  budget.report(fuzz::describe(sent, *c1, *c2) + "; " + c2->detail);
  // `dropped` counts the items of a vision sample, so it may exceed the samples received.
  EXPECT_EQ(fuzz::check_counts(*c1, *c2, sent, /*dropped_at_most_received=*/false), "");
  // /initialpose is reliable (nothing lost on loopback) and one sample is one command or one drop:
  // exactly the valid ones became set poses.
  const std::string expected_poses = "initialpose=" + std::to_string(poses_sent.own) + "/" +
                                     std::to_string(poses_sent.own + poses_sent.invalid);
  EXPECT_NE(c2->detail.find(expected_poses), std::string::npos) << expected_poses << " in " << c2->detail;

  // Still bridging: a clean marking sample becomes `detections`, a localized fused state /ilm/pose.
  const unsigned long long detections_before = detections_out, poses_before = poses_out;
  EXPECT_TRUE(test::wait_until(
      [&] {
        MarkingArray m;
        m.header().frame_id("base_footprint");
        m.header().stamp().sec(static_cast<std::int32_t>(dds::now_seconds()));
        soccer_vision_3d_msgs::msg::dds_::MarkingIntersection_ item;
        item.center().x(1.0);
        item.num_rays(3);
        item.confidence().confidence(0.8f);
        m.intersections().push_back(item);
        markings.write(m);
        msg::FusedState f;
        f.robot_id(kRobot);
        f.stamp(dds::to_stamp(dds::now_seconds()));
        f.localized(true);
        f.covariance({0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.001});
        fused.write(f);
        pace();
        return detections_out > detections_before && poses_out > poses_before;
      },
      5s))
      << "ilm-ros-bridge bridges nothing after the fuzz: " << s.latest()->detail;
}

}  // namespace
}  // namespace ilm
