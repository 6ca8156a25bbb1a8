// ilm-log-player as a real process over loopback DDS, in front of the sim deployment's
// ilm-perception (config/deploy/sim.yaml): a recorded log's frames come out of perception as
// `landmarks` unchanged (the player is a camera at the body origin and the deployment's camera pose
// is the identity), numbered from 1 and stamped with the log's times, at the log's own pace; its
// odometry goes out on `odometry`; the player exits 0 at the log's end with its counts in `health`,
// SIGTERM stops it within 2 s even in a long pause of the log, and a malformed log exits non-zero
// naming the file and the line. Each test runs on its own DDS domain.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "ilm/dds/service.hpp"
#include "ilm/recording/jsonl_log.hpp"
#include "pipeline_processes.hpp"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;

/// The test's side: the readers of what the player and perception publish, and the two processes.
class PlayerHarness {
 public:
  /// Starts the deployment's ilm-perception on `domain`, with the test's readers already there.
  explicit PlayerHarness(int domain)
      : domain_(domain),
        participant_(domain, dds::default_profiles_path(), "test_log_player_service"),
        landmarks_(participant_, "landmarks",
                   [this](const msg::Landmarks& l, const dds::fdds::SampleInfo&) {
                     std::lock_guard<std::mutex> lock(mutex_);
                     landmarks_received_.push_back(l);
                   }),
        odometry_(participant_, "odometry",
                  [this](const msg::Odometry&, const dds::fdds::SampleInfo&) { ++odometry_received_; }),
        health_(participant_, "health",
                [this](const msg::Health& h, const dds::fdds::SampleInfo&) {
                  std::lock_guard<std::mutex> lock(mutex_);
                  last_health_[std::string(h.process())] = h;
                }),
        perception_(test::pipeline_command("ilm-perception", domain)) {}

  /// Perception runs and its `landmarks` reach this participant, so the player may start.
  bool perception_ready() {
    return test::wait_until([&] { return landmarks_.matched() > 0 && health("ilm-perception"); }, 10s);
  }
  /// Starts ilm-log-player on `log` with `extra_args`.
  test::ChildProcess& play(const std::string& log, const std::vector<std::string>& extra_args = {}) {
    std::vector<std::string> argv = {test::service_binary("ilm-log-player"), log, "--domain",
                                     std::to_string(domain_)};
    argv.insert(argv.end(), extra_args.begin(), extra_args.end());
    return player_.emplace(argv);
  }
  std::vector<msg::Landmarks> landmarks() {
    std::lock_guard<std::mutex> lock(mutex_);
    return landmarks_received_;
  }
  std::optional<msg::Health> health(const std::string& process) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = last_health_.find(process);
    return it == last_health_.end() ? std::nullopt : std::optional<msg::Health>(it->second);
  }
  /// Waits for the player's last health sample (HEALTH_STOPPING, reliable and flushed at its exit).
  std::optional<msg::Health> player_final_health() {
    test::wait_until(
        [&] {
          const auto h = health("ilm-log-player");
          return h && h->state() == msg::HEALTH_STOPPING;
        },
        2s);
    return health("ilm-log-player");
  }
  int odometry_received() const { return odometry_received_; }

 private:
  int domain_;
  dds::Participant participant_;
  std::mutex mutex_;
  std::vector<msg::Landmarks> landmarks_received_;
  std::atomic<int> odometry_received_{0};
  std::map<std::string, msg::Health> last_health_;
  dds::Reader<msg::Landmarks, msg::LandmarksPubSubType> landmarks_;
  dds::Reader<msg::Odometry, msg::OdometryPubSubType> odometry_;
  dds::Reader<msg::Health, msg::HealthPubSubType> health_;
  test::ChildProcess perception_;             // stopped before the readers go
  std::optional<test::ChildProcess> player_;  // stopped first
};

/// Frames and odometry in the log format, as a recorder writes them.
std::string make_log(int frames, double rate, double t0) {
  std::ostringstream out;
  for (int k = 0; k < frames; ++k) {
    const double t = t0 + k / rate;
    recording::FrameRecord f;
    f.t = t;
    f.landmarks = {{LandmarkType::X, {1.0 + 0.01 * k, -0.5}, 0.9}};
    out << recording::to_json(f).dump() << "\n";
    out << recording::to_json(recording::OdometryRecord{t + 0.5 / rate, {0.3, 0.0, 0.1}}).dump() << "\n";
  }
  return out.str();
}

TEST(LogPlayerService, PlaysALogAtItsOwnPaceThroughPerceptionAndExits) {
  const TempDir dir;
  PlayerHarness h(test::domain(0));
  ASSERT_TRUE(h.perception_ready()) << "ilm-perception did not come up within 10 s";
  const auto start = std::chrono::steady_clock::now();
  test::ChildProcess& player = h.play(dir.write("short.jsonl", make_log(40, 20.0, 50.0)));
  ASSERT_EQ(test::exit_problem(player.wait_for_exit(15s)), "") << "ilm-log-player";
  EXPECT_GE(std::chrono::steady_clock::now() - start, 1900ms) << "40 frames at 20 Hz played faster than 2 s";
  const auto frames = h.landmarks();
  EXPECT_GE(frames.size(), 36u) << "fewer than 90 % of the log's frames arrived";
  for (const auto& f : frames) {
    EXPECT_EQ(f.robot_id(), "robot1");
    ASSERT_GE(f.frame_id(), 1u);
    ASSERT_LE(f.frame_id(), 40u);
    const int k = static_cast<int>(f.frame_id()) - 1;
    EXPECT_NEAR(dds::to_seconds(f.stamp()), 50.0 + k / 20.0, 1e-6);
    ASSERT_EQ(f.items().size(), 1u);
    EXPECT_EQ(f.items()[0].type(), msg::LANDMARK_X);
    EXPECT_NEAR(f.items()[0].x(), 1.0 + 0.01 * k, 1e-9) << "the log's body-frame landmark moved";
    EXPECT_NEAR(f.items()[0].y(), -0.5, 1e-9);
  }
  EXPECT_GE(h.odometry_received(), 36) << "the log's odometry was not published";
  const auto health = h.player_final_health();
  ASSERT_TRUE(health && health->state() == msg::HEALTH_STOPPING) << "no final health of the player";
  EXPECT_EQ(health->published(), 80u) << health->detail().c_str();
  EXPECT_EQ(health->dropped(), 0u) << health->detail().c_str();
  EXPECT_NE(std::string(health->detail().c_str()).find("log played to its end"), std::string::npos)
      << health->detail().c_str();
}

TEST(LogPlayerService, PlaysTheSampleLogAsFastAsPossible) {
  const std::string path = test::source_path("tests/data/sample_log.jsonl");
  std::ifstream in(path);
  unsigned long long log_frames = 0, log_odometry = 0;
  for (std::string line; std::getline(in, line);) {
    recording::Record r;
    if (recording::parse_line(line, r)) continue;
    log_frames += r.kind == recording::Record::Kind::Frame;
    log_odometry += r.kind == recording::Record::Kind::Odometry;
  }
  ASSERT_GT(log_frames, 100u);
  PlayerHarness h(test::domain(1));
  ASSERT_TRUE(h.perception_ready());
  test::ChildProcess& player = h.play(path, {"--as-fast-as-possible"});
  ASSERT_EQ(test::exit_problem(player.wait_for_exit(20s)), "") << "ilm-log-player";
  // The player's counts come from its reliable final health sample: every record written.
  const auto health = h.player_final_health();
  ASSERT_TRUE(health && health->state() == msg::HEALTH_STOPPING) << "no final health of the player";
  EXPECT_EQ(health->published(), log_frames + log_odometry) << health->detail().c_str();
  EXPECT_EQ(health->dropped(), 0u) << health->detail().c_str();
  // `detections` is best effort, so perception may miss frames of a burst; of those it took in,
  // it drops none (the sample log is clean) and publishes every one.
  ASSERT_TRUE(test::wait_until(
      [&] {
        const auto p = h.health("ilm-perception");
        return p && p->received() > 0 && p->published() == p->received();
      },
      3s));
  const auto perception = h.health("ilm-perception");
  EXPECT_EQ(perception->dropped(), 0u) << perception->detail().c_str();
  EXPECT_LE(perception->received(), log_frames);
  std::printf("perception took in %llu of the %llu frames played as fast as possible\n",
              static_cast<unsigned long long>(perception->received()), log_frames);
  EXPECT_FALSE(h.landmarks().empty());
}

TEST(LogPlayerService, SigtermInterruptsPlayingWithinTwoSeconds) {
  const TempDir dir;
  const std::string log = make_log(2, 20.0, 0.0) + make_log(2, 20.0, 600.0);  // a 10-minute pause
  PlayerHarness h(test::domain(2));
  ASSERT_TRUE(h.perception_ready());
  test::ChildProcess& player = h.play(dir.write("gap.jsonl", log));
  ASSERT_TRUE(test::wait_until([&] { return h.landmarks().size() >= 1; }, 10s));
  // Into the 10-minute pause: its start is not visible here (keep-last-1 may drop the second
  // frame), so 0.2 s past the first, which is 0.05 s before it.
  std::this_thread::sleep_for(200ms);
  player.signal(SIGTERM);
  ASSERT_EQ(test::exit_problem(player.wait_for_exit(2s)), "") << "ilm-log-player";
}

TEST(LogPlayerService, MalformedLogExitsNonZeroNamingFileAndLine) {
  const TempDir dir;
  const std::string bad = dir.write("bad.jsonl", make_log(1, 20.0, 0.0) + "{\"t\": 1.0, \"landmarks\": 3}\n");
  const auto [code, output] = test::run_capture(test::service_binary("ilm-log-player"),
                                                bad + " --domain " + std::to_string(test::domain(3)));
  EXPECT_EQ(code, dds::kExitError) << output;
  EXPECT_NE(output.find(bad + ":3"), std::string::npos) << output;
  const auto [missing_code, missing] =
      test::run_capture(test::service_binary("ilm-log-player"),
                        dir.path("none.jsonl") + " --domain " + std::to_string(test::domain(3)));
  EXPECT_EQ(missing_code, dds::kExitError) << missing;
  EXPECT_NE(missing.find("none.jsonl: cannot open the log"), std::string::npos) << missing;
}

}  // namespace
}  // namespace ilm
