// ilm-sim as a real process over loopback DDS: it publishes detections, odometry, ground truth and
// health at their rates, its detections are the landmarks its camera sees from the true pose (with
// the configured noise), the robot starts on its own touch line and follows the trajectory, a seed
// repeats a run, SIGTERM stops it cleanly, and a bad --config is refused naming the file and key.
// Each test runs on its own DDS domains (test::domain, tests/domains.txt).
#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "child_process.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/sim/camera.hpp"
#include "ilm/sim/trajectory.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;
using SteadyTime = std::chrono::steady_clock::time_point;

template <class T>
struct Received {
  T sample;
  SteadyTime at;      ///< when the test took it
  double wall = 0.0;  ///< [s since the epoch] the same instant on the system clock
};

std::int64_t ns_of(const msg::TimeStamp& stamp) {
  return static_cast<std::int64_t>(stamp.sec()) * 1000000000 + stamp.nanosec();
}

/// [ns] the simulator's tick k of a stream at `rate` (its schedule, see services/ilm-sim).
std::int64_t tick_ns(std::int64_t k, double rate) {
  return std::llround(static_cast<double>(k) * 1e9 / rate);
}

/// The test's subscriptions to every topic ilm-sim publishes, on one domain.
class SimListener {
 public:
  explicit SimListener(int domain)
      : participant_(domain, dds::default_profiles_path(), "test_sim_service"),
        detections_(
            participant_, "detections",
            [this](const msg::Detections& s, const dds::fdds::SampleInfo&) { keep(detection_log_, s); }),
        odometry_(participant_, "odometry",
                  [this](const msg::Odometry& s, const dds::fdds::SampleInfo&) { keep(odometry_log_, s); }),
        ground_truth_(
            participant_, "sim/ground_truth",
            [this](const msg::GroundTruth& s, const dds::fdds::SampleInfo&) { keep(truth_log_, s); }),
        health_(participant_, "health",
                [this](const msg::Health& s, const dds::fdds::SampleInfo&) { keep(health_log_, s); }) {}

  std::vector<Received<msg::Detections>> detections() { return copy(detection_log_); }
  std::vector<Received<msg::Odometry>> odometry() { return copy(odometry_log_); }
  std::vector<Received<msg::GroundTruth>> ground_truth() { return copy(truth_log_); }
  std::vector<Received<msg::Health>> health() { return copy(health_log_); }

  /// The true poses by stamp [ns since the epoch].
  std::map<std::int64_t, Pose2> truth_by_stamp() {
    std::map<std::int64_t, Pose2> out;
    for (const auto& g : ground_truth()) out[ns_of(g.sample.stamp())] = dds::from_msg(g.sample.pose());
    return out;
  }

 private:
  template <class T>
  void keep(std::vector<Received<T>>& log, const T& sample) {
    const Received<T> r{sample, std::chrono::steady_clock::now(), dds::now_seconds()};
    std::lock_guard<std::mutex> lock(mutex_);
    log.push_back(r);
  }
  template <class T>
  std::vector<T> copy(const std::vector<T>& log) {
    std::lock_guard<std::mutex> lock(mutex_);
    return log;
  }

  dds::Participant participant_;
  std::mutex mutex_;
  std::vector<Received<msg::Detections>> detection_log_;
  std::vector<Received<msg::Odometry>> odometry_log_;
  std::vector<Received<msg::GroundTruth>> truth_log_;
  std::vector<Received<msg::Health>> health_log_;
  // Readers last: destroyed first, so no callback runs into the logs' destruction.
  dds::Reader<msg::Detections, msg::DetectionsPubSubType> detections_;
  dds::Reader<msg::Odometry, msg::OdometryPubSubType> odometry_;
  dds::Reader<msg::GroundTruth, msg::GroundTruthPubSubType> ground_truth_;
  dds::Reader<msg::Health, msg::HealthPubSubType> health_;
};

std::vector<std::string> sim_command(int domain, const std::vector<std::string>& args) {
  std::vector<std::string> out = {test::service_binary("ilm-sim"), "--domain", std::to_string(domain)};
  out.insert(out.end(), args.begin(), args.end());
  return out;
}

/// Samples taken in [from, from + length).
template <class T>
std::size_t count_in(const std::vector<Received<T>>& log, SteadyTime from, std::chrono::milliseconds length) {
  return static_cast<std::size_t>(std::count_if(
      log.begin(), log.end(), [&](const Received<T>& r) { return r.at >= from && r.at < from + length; }));
}

bool exited_with_zero(const std::optional<int>& status) {
  return status && WIFEXITED(*status) && WEXITSTATUS(*status) == 0;
}

const FieldMap& adult_map() {
  static const FieldMap map = FieldMap::from_dimensions(FieldDimensions::adult_size());
  return map;
}

/// Distance from `p_world` to the nearest map landmark of `type`.
double distance_to_landmark(const Eigen::Vector2d& p_world, LandmarkType type) {
  double best = INFINITY;
  for (const Landmark& l : adult_map().landmarks())
    if (l.type == type) best = std::min(best, (l.p_world - p_world).norm());
  return best;
}

/// Checks every frame that has a true pose at its stamp: each detection, taken to the world by that
/// pose, lies within `tolerance` of a landmark of its type. Returns the number of frames checked.
std::size_t check_frames_against_truth(const std::vector<Received<msg::Detections>>& frames,
                                       const std::map<std::int64_t, Pose2>& truth, double tolerance) {
  std::size_t checked = 0;
  for (const auto& f : frames) {
    const auto it = truth.find(ns_of(f.sample.stamp()));
    if (it == truth.end()) continue;
    ++checked;
    for (const msg::LandmarkDetection& d : f.sample.items()) {
      const auto type = dds::from_msg(d.type());
      EXPECT_TRUE(type.has_value()) << "unknown landmark type " << d.type();
      if (!type) continue;
      const Eigen::Vector2d p_world = it->second.transform({d.x(), d.y()});
      EXPECT_LE(distance_to_landmark(p_world, *type), tolerance)
          << "frame " << f.sample.frame_id() << ": detection (" << d.x() << ", " << d.y() << ") seen from ("
          << it->second.x << ", " << it->second.y << ", " << it->second.theta << ") is on no landmark";
    }
  }
  return checked;
}

/// [ns since the epoch] the simulation's time 0, from a frame's id and stamp (frame k+1 at tick k).
std::int64_t sim_start_ns(const msg::Detections& frame, double frame_rate) {
  return ns_of(frame.stamp()) - tick_ns(static_cast<std::int64_t>(frame.frame_id()) - 1, frame_rate);
}

TEST(SimService, PublishesEveryTopicAtItsRateAndStopsOnSigterm) {
  constexpr int kDomain = test::domain(0);
  SimListener listener(kDomain);
  test::ChildProcess sim(sim_command(kDomain, {"--seed", "5", "--standing-time", "6"}));
  ASSERT_TRUE(test::wait_until([&] { return !listener.odometry().empty(); }, 10s))
      << "no odometry from ilm-sim within 10 s";
  const SteadyTime first = listener.odometry().front().at;
  // Two seconds of traffic, after a quarter second for every reader to be matched.
  std::this_thread::sleep_until(first + 2500ms);
  const auto odometry = listener.odometry();
  const auto frames = listener.detections();
  const std::size_t odometry_count = count_in(odometry, first + 250ms, 2000ms);
  const std::size_t frame_count = count_in(frames, first + 250ms, 2000ms);
  EXPECT_GE(odometry_count, 140u) << "odometry far below 100 Hz";
  EXPECT_LE(odometry_count, 260u) << "odometry far above 100 Hz";
  EXPECT_GE(frame_count, 28u) << "detections far below 20 Hz";
  EXPECT_LE(frame_count, 52u) << "detections far above 20 Hz";
  EXPECT_GE(count_in(listener.ground_truth(), first + 250ms, 2000ms), 140u) << "ground truth below 100 Hz";

  sim.signal(SIGTERM);
  const auto status = sim.wait_for_exit(2s);
  ASSERT_TRUE(status.has_value()) << "ilm-sim did not stop within 2 s of SIGTERM";
  EXPECT_TRUE(exited_with_zero(status)) << "exit status " << *status;

  // Stamps: the simulation time, which is the wall-clock time; 10 ms apart for odometry.
  for (const auto& o : odometry) {
    EXPECT_EQ(o.sample.robot_id(), "robot1");
    EXPECT_NEAR(dds::to_seconds(o.sample.stamp()), o.wall, 0.5)
        << "odometry stamp is not the wall-clock time";
  }
  for (std::size_t i = 1; i < odometry.size(); ++i) {
    const std::int64_t step = ns_of(odometry[i].sample.stamp()) - ns_of(odometry[i - 1].sample.stamp());
    EXPECT_GT(step, 0) << "odometry stamps go back";
    EXPECT_EQ(step % 10000000, 0) << "odometry stamps are not on the 10 ms grid";
  }
  // Frames: ids increase, stamps on the 50 ms grid of the ids, landmarks where the truth says.
  ASSERT_FALSE(frames.empty());
  const std::int64_t start_ns = sim_start_ns(frames.front().sample, 20.0);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const msg::Detections& f = frames[i].sample;
    EXPECT_EQ(f.robot_id(), "robot1");
    if (i > 0) {
      EXPECT_GT(f.frame_id(), frames[i - 1].sample.frame_id()) << "frame ids do not increase";
    }
    EXPECT_EQ(sim_start_ns(f, 20.0), start_ns) << "frame " << f.frame_id() << " is off the 20 Hz grid";
  }
  const std::size_t checked =
      check_frames_against_truth(frames, listener.truth_by_stamp(), 0.5 * std::sqrt(2.0) + 1e-9);
  EXPECT_GE(checked, frames.size() * 8 / 10) << "ground truth missing at most frame stamps";
  std::size_t seen = 0;
  for (const auto& f : frames) seen += f.sample.items().size();
  EXPECT_GT(seen, 3 * frames.size()) << "the camera sees almost nothing from the touch line";

  // The robot stands on its own touch line, facing the field (-L/4, -W/2, +90 deg).
  const auto truth = listener.ground_truth();
  ASSERT_FALSE(truth.empty());
  for (const auto& g : truth) {
    const double t = static_cast<double>(ns_of(g.sample.stamp()) - start_ns) * 1e-9;
    if (t >= 6.0) continue;
    EXPECT_NEAR(g.sample.pose().x(), -3.5, 1e-9);
    EXPECT_NEAR(g.sample.pose().y(), -4.5, 1e-9);
    EXPECT_NEAR(g.sample.pose().theta(), M_PI / 2.0, 1e-9);
  }
  // Health: this process, once a second, counting what it sent.
  const auto health = listener.health();
  ASSERT_FALSE(health.empty()) << "no health sample";
  EXPECT_EQ(health.front().sample.process(), "ilm-sim");
  EXPECT_EQ(health.front().sample.robot_id(), "robot1");
  bool ok_with_counts = false;
  for (const auto& h : health)
    ok_with_counts |= h.sample.state() == msg::HEALTH_OK && h.sample.published() > 100;
  EXPECT_TRUE(ok_with_counts) << "no HEALTH_OK sample counting the published samples";
  EXPECT_GE(health.size(), 2u) << "health is not published every second";
}

TEST(SimService, NoiselessDetectionsAreExactlyTheVisibleLandmarksAlongTheTrajectory) {
  constexpr int kDomain = test::domain(4);
  SimListener listener(kDomain);
  test::ChildProcess sim(
      sim_command(kDomain, {"--noise", "0", "--shape", "x", "--speed", "1.0", "--standing-time", "0.5",
                            "--frame-rate", "10", "--duration", "4", "--seed", "2"}));
  ASSERT_TRUE(test::wait_until([&] { return !listener.detections().empty(); }, 10s));
  const SteadyTime first = listener.detections().front().at;
  const auto status = sim.wait_for_exit(15s);
  ASSERT_TRUE(status.has_value()) << "ilm-sim --duration 4 did not stop by itself";
  EXPECT_TRUE(exited_with_zero(status));
  const auto frames = listener.detections();
  const std::size_t in_window = count_in(frames, first + 250ms, 2000ms);
  EXPECT_GE(in_window, 14u) << "--frame-rate 10 not held";
  EXPECT_LE(in_window, 26u) << "--frame-rate 10 not held";

  const auto truth = listener.truth_by_stamp();
  ASSERT_FALSE(truth.empty());
  const std::int64_t start_ns = sim_start_ns(frames.front().sample, 10.0);
  // The ground truth is the X trajectory entered from the touch line, at every stamp.
  sim::TrajectoryConfig trajectory_config;
  trajectory_config.speed = 1.0;
  trajectory_config.standing_time = 0.5;
  trajectory_config.seed = 2;
  const sim::Trajectory trajectory =
      sim::Trajectory::make(sim::TrajectoryShape::X, adult_map().dimensions(), trajectory_config);
  for (const auto& [stamp_ns, pose] : truth) {
    const double t = static_cast<double>(stamp_ns - start_ns) * 1e-9;
    EXPECT_GE(t, 0.0);
    EXPECT_LT(t, 4.0) << "a sample after --duration 4";
    const Pose2 expected = trajectory.at(t).pose;
    EXPECT_NEAR(pose.x, expected.x, 1e-9) << "t = " << t;
    EXPECT_NEAR(pose.y, expected.y, 1e-9) << "t = " << t;
    EXPECT_NEAR(std::remainder(pose.theta - expected.theta, 2 * M_PI), 0.0, 1e-9) << "t = " << t;
  }
  EXPECT_GT((truth.rbegin()->second.translation() - truth.begin()->second.translation()).norm(), 1.5)
      << "the robot did not walk";

  // Exactly on a landmark of the right type, and every visible landmark is reported.
  EXPECT_GE(check_frames_against_truth(frames, truth, 1e-6), frames.size() * 8 / 10);
  const sim::CameraModel camera;
  for (const auto& f : frames) {
    const auto it = truth.find(ns_of(f.sample.stamp()));
    if (it == truth.end()) continue;
    std::size_t visible = 0;
    for (const Landmark& l : adult_map().landmarks())
      visible += sim::is_visible(camera, it->second, l.p_world);
    EXPECT_EQ(f.sample.items().size(), visible) << "frame " << f.sample.frame_id();
  }
}

/// One run of `ilm-sim <args> --duration 3` on `domain`, to its end: what the test received.
struct SimRun {
  std::map<unsigned long long, msg::Detections> frames;  ///< by frame id
  std::map<std::int64_t, msg::Odometry> odometry;        ///< by tick index
};

void expect_same_frame(const msg::Detections& a, const msg::Detections& b) {
  ASSERT_EQ(a.items().size(), b.items().size()) << "frame " << a.frame_id();
  for (std::size_t i = 0; i < a.items().size(); ++i) {
    EXPECT_EQ(a.items()[i].type(), b.items()[i].type()) << "frame " << a.frame_id();
    EXPECT_EQ(a.items()[i].x(), b.items()[i].x()) << "frame " << a.frame_id();
    EXPECT_EQ(a.items()[i].y(), b.items()[i].y()) << "frame " << a.frame_id();
  }
}

bool same_frame(const msg::Detections& a, const msg::Detections& b) {
  if (a.items().size() != b.items().size()) return false;
  for (std::size_t i = 0; i < a.items().size(); ++i)
    if (a.items()[i].type() != b.items()[i].type() || a.items()[i].x() != b.items()[i].x() ||
        a.items()[i].y() != b.items()[i].y())
      return false;
  return true;
}

TEST(SimService, TheSameSeedRepeatsTheRun) {
  const std::vector<std::string> noisy = {"--noise",           "0.3", "--misclassification", "0.2",
                                          "--false-positives", "1",   "--miss-rate",         "0.1",
                                          "--duration",        "3"};
  const auto with_seed = [&](const std::string& seed) {
    std::vector<std::string> args = noisy;
    args.insert(args.end(), {"--seed", seed});
    return args;
  };
  // Three runs side by side, each on its own domain: two with seed 42, one with seed 43.
  SimListener la(test::domain(1)), lb(test::domain(2)), lc(test::domain(3));
  test::ChildProcess a(sim_command(test::domain(1), with_seed("42")));
  test::ChildProcess b(sim_command(test::domain(2), with_seed("42")));
  test::ChildProcess c(sim_command(test::domain(3), with_seed("43")));
  for (auto* p : {&a, &b, &c}) {
    const auto status = p->wait_for_exit(15s);
    ASSERT_TRUE(status.has_value()) << "ilm-sim --duration 3 did not stop by itself";
    EXPECT_TRUE(exited_with_zero(status));
  }
  const auto collect = [](SimListener& l) {
    SimRun run;
    const auto frames = l.detections();
    if (frames.empty()) return run;
    const std::int64_t start_ns = sim_start_ns(frames.front().sample, 20.0);
    for (const auto& f : frames) run.frames[f.sample.frame_id()] = f.sample;
    for (const auto& o : l.odometry())
      run.odometry[(ns_of(o.sample.stamp()) - start_ns) / 10000000] = o.sample;
    return run;
  };
  const SimRun ra = collect(la), rb = collect(lb), rc = collect(lc);
  std::size_t common = 0;
  for (const auto& [id, frame] : ra.frames) {
    const auto it = rb.frames.find(id);
    if (it == rb.frames.end()) continue;
    ++common;
    expect_same_frame(frame, it->second);
  }
  EXPECT_GE(common, 20u) << "too few frames received from both runs";
  std::size_t common_odometry = 0;
  for (const auto& [k, o] : ra.odometry) {
    const auto it = rb.odometry.find(k);
    if (it == rb.odometry.end()) continue;
    ++common_odometry;
    EXPECT_EQ(o.v_forward(), it->second.v_forward()) << "odometry tick " << k;
    EXPECT_EQ(o.v_side(), it->second.v_side()) << "odometry tick " << k;
    EXPECT_EQ(o.yaw_rate(), it->second.yaw_rate()) << "odometry tick " << k;
  }
  EXPECT_GE(common_odometry, 100u);
  std::size_t different = 0;
  for (const auto& [id, frame] : ra.frames)
    if (const auto it = rc.frames.find(id); it != rc.frames.end())
      different += !same_frame(frame, it->second);
  EXPECT_GT(different, 10u) << "another seed gives the same frames";
}

/// A scratch directory, removed with its files.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "ilm_test_sim_XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    dir_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

 private:
  std::filesystem::path dir_;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Runs ilm-sim with `args` to its end, its standard error into `stderr_path`; the exit status.
std::optional<int> run_to_end(int domain, const std::vector<std::string>& args,
                              const std::string& stderr_path) {
  std::string command = "exec";
  for (const std::string& a : sim_command(domain, args)) command += " '" + a + "'";
  test::ChildProcess sim({"/bin/sh", "-c", command + " 2> '" + stderr_path + "'"});
  return sim.wait_for_exit(10s);
}

TEST(SimService, ABadConfigFileIsRefusedNamingTheFileAndTheKey) {
  const ScratchDir dir;
  struct Case {
    const char* yaml;
    const char* key;
  };
  for (const Case& c : {Case{"frame_rate: fast\n", "frame_rate"}, Case{"speed: 1\nfov_deg: 90\n", "fov_deg"},
                        Case{"miss_rate: 1.5\n", "miss_rate"}}) {
    const std::string config = dir.write("bad_sim.yaml", c.yaml);
    const auto status = run_to_end(test::domain(5), {"--config", config}, dir.path("stderr.txt"));
    ASSERT_TRUE(status.has_value()) << "ilm-sim did not exit on a bad config";
    EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) != 0) << c.yaml;
    const std::string err = read_text(dir.path("stderr.txt"));
    EXPECT_NE(err.find(config), std::string::npos) << "the error does not name the file: " << err;
    EXPECT_NE(err.find(std::string("'") + c.key + "'"), std::string::npos)
        << "the error does not name the key: " << err;
  }
  const auto missing =
      run_to_end(test::domain(5), {"--config", dir.path("none.yaml")}, dir.path("stderr.txt"));
  ASSERT_TRUE(missing.has_value());
  EXPECT_TRUE(WIFEXITED(*missing) && WEXITSTATUS(*missing) != 0);
  EXPECT_NE(read_text(dir.path("stderr.txt")).find(dir.path("none.yaml")), std::string::npos);
  const auto bad_option = run_to_end(test::domain(5), {"--frame-rate", "-1"}, dir.path("stderr.txt"));
  ASSERT_TRUE(bad_option.has_value());
  EXPECT_TRUE(WIFEXITED(*bad_option) && WEXITSTATUS(*bad_option) != 0) << "--frame-rate -1 was accepted";
}

TEST(SimService, TheCommandLineOverridesTheConfigFile) {
  constexpr int kDomain = test::domain(6);
  const ScratchDir dir;
  const std::string config =
      dir.write("sim.yaml", "robot_id: yamlbot\nframe_rate: 5\nduration: 30\nnoise: 0\nstanding_time: 10\n");
  SimListener listener(kDomain);
  test::ChildProcess sim(
      sim_command(kDomain, {"--config", config, "--frame-rate", "10", "--duration", "2.5"}));
  const auto status = sim.wait_for_exit(15s);
  ASSERT_TRUE(status.has_value()) << "--duration 2.5 did not replace the file's duration 30";
  EXPECT_TRUE(exited_with_zero(status));
  const auto frames = listener.detections();
  ASSERT_GE(frames.size(), 5u);
  const std::int64_t start_ns = sim_start_ns(frames.front().sample, 10.0);
  for (const auto& f : frames) {
    EXPECT_EQ(f.sample.robot_id(), "yamlbot") << "the file's robot_id was not applied";
    EXPECT_EQ(sim_start_ns(f.sample, 10.0), start_ns) << "frames are not at the command line's 10 Hz";
  }
  // The file's noise 0 holds: detections exactly on landmarks.
  EXPECT_GE(check_frames_against_truth(frames, listener.truth_by_stamp(), 1e-6), frames.size() * 8 / 10);
}

// ilm-sim stands in for the robot and the world, which go on when a process restarts
// (services/ilm-sim/sim_resume.hpp): killed and started again with its resume point, it resumes
// the run at the time of now. The frames after the restart carry the first instance's time base
// and frame ids and are, frame for frame, those of an uninterrupted run with the same seed: the
// robot walked on while the simulator was down, nothing jumps back to the touch line.
TEST(SimService, KilledAndStartedAgainItResumesTheRunAtTheTimeOfNow) {
  const ScratchDir dir;
  const std::string resume = dir.path("resume.json");
  const std::vector<std::string> args = {"--seed", "7", "--standing-time", "0.5"};
  std::vector<std::string> resumable = args;
  resumable.insert(resumable.end(), {"--resume-file", resume});
  SimListener listener(test::domain(7)), reference_listener(test::domain(8));
  auto first = std::make_unique<test::ChildProcess>(sim_command(test::domain(7), resumable));
  test::ChildProcess reference(sim_command(test::domain(8), args));
  std::this_thread::sleep_for(3s);
  first->signal(SIGKILL);
  ASSERT_TRUE(first->wait_for_exit(2s).has_value());
  first.reset();
  ASSERT_TRUE(std::filesystem::exists(resume)) << "no resume point left by the killed simulator";
  const SteadyTime killed = std::chrono::steady_clock::now();
  const auto before = listener.detections();
  ASSERT_FALSE(before.empty());
  std::this_thread::sleep_for(1s);  // down for a second (and its start-up): the world goes on
  test::ChildProcess second(sim_command(test::domain(7), resumable));
  std::this_thread::sleep_for(2500ms);
  second.signal(SIGTERM);
  reference.signal(SIGTERM);
  EXPECT_TRUE(exited_with_zero(second.wait_for_exit(5s)));
  EXPECT_TRUE(exited_with_zero(reference.wait_for_exit(5s)));
  EXPECT_TRUE(std::filesystem::exists(resume)) << "a signal does not end the run: the point stays";

  std::map<unsigned long long, msg::Detections> uninterrupted;
  for (const auto& f : reference_listener.detections()) uninterrupted[f.sample.frame_id()] = f.sample;
  const std::int64_t start_ns = sim_start_ns(before.front().sample, 20.0);
  const unsigned long long last_before = before.back().sample.frame_id();
  std::size_t after = 0, compared = 0;
  unsigned long long first_after = 0;
  for (const auto& f : listener.detections()) {
    if (f.at < killed) continue;
    ++after;
    if (!first_after) first_after = f.sample.frame_id();
    EXPECT_EQ(sim_start_ns(f.sample, 20.0), start_ns)
        << "frame " << f.sample.frame_id() << ": another time base";
    const auto it = uninterrupted.find(f.sample.frame_id());
    if (it == uninterrupted.end()) continue;
    ++compared;
    expect_same_frame(f.sample, it->second);
  }
  std::printf("killed after frame %llu; resumed at frame %llu, %zu frames after it, %zu compared\n",
              last_before, first_after, after, compared);
  ASSERT_GT(after, 20u) << "the restarted simulator published too few frames";
  // Down for 1 s plus its start-up: at 20 Hz more than 20 frames were never published.
  EXPECT_GT(first_after, last_before + 20);
  EXPECT_GT(compared, 20u) << "too few frames of both runs to compare";
}

TEST(SimService, AFinishedRunLeavesNoResumePointAndAStaleOneIsIgnored) {
  const ScratchDir dir;
  const std::string resume = dir.path("resume.json");
  const std::string log = dir.path("sim.err");
  // A run to its end removes its point: the next instance starts a run of its own.
  ASSERT_TRUE(
      exited_with_zero(run_to_end(test::domain(7), {"--duration", "1.5", "--resume-file", resume}, log)));
  EXPECT_FALSE(std::filesystem::exists(resume)) << read_text(log);
  // A point older than --resume-max-age, another run's (seed) and a malformed one: started afresh,
  // each said on standard error.
  const double now =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  const auto point = [&](int seed, double age) {
    return "{\"robot_id\": \"robot1\", \"shape\": \"rectangle\", \"seed\": " + std::to_string(seed) +
           ", \"start_ns\": " + std::to_string(static_cast<long long>((now - 100.0) * 1e9)) +
           ", \"written_at\": " + std::to_string(now - age) + "}";
  };
  const std::pair<std::string, std::string> cases[] = {{point(1, 30.0), "s old"},
                                                       {point(99, 0.0), "another run's resume point"},
                                                       {"{\"robot_id\": 3", "malformed resume point"}};
  for (const auto& [text, reason] : cases) {
    dir.write("resume.json", text);
    SimListener listener(test::domain(8));
    ASSERT_TRUE(
        exited_with_zero(run_to_end(test::domain(8), {"--duration", "1.5", "--resume-file", resume}, log)));
    const std::string err = read_text(log);
    EXPECT_NE(err.find(reason), std::string::npos) << err;
    EXPECT_NE(err.find("the run starts afresh"), std::string::npos) << err;
    const auto frames = listener.detections();
    ASSERT_FALSE(frames.empty()) << reason;
    EXPECT_LE(frames.front().sample.frame_id(), 3u) << reason << ": not started afresh";
  }
}

}  // namespace
}  // namespace ilm
