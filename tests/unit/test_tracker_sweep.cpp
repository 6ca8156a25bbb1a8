// The tracker against the method it wraps. Every rule of the tracker (motion limits, the mirror
// test, the residual test, the lost state, relocalization) is a heuristic on top of the paper's
// framework; none may make the result worse than plain mode (TrackerConfig::enabled false: every
// ILM fix taken, the last fix the next guess). This sweeps cameras, detection noise, trajectories
// and odometry that the tracker's settings were not tuned on, runs both modes on the same frames and
// compares how many frames each localizes correctly and the position RMSE over its localized frames.
//
// ILM_SWEEP_SEEDS=N runs every scenario with N seeds (default 1) for a longer sweep;
// ILM_SWEEP_SEED_OFFSET=K starts at seed K + 1 (a check on seeds nothing was tuned on).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ilm/core/fused_localizer.hpp"
#include "ilm/sim/camera.hpp"
#include "ilm/sim/odometry.hpp"
#include "ilm/sim/trajectory.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

using test::adult_map;

enum class Noise { None, Paper, PaperWithOutliers };
enum class Path { CentreSpot, TouchLines, GoalAreas, RandomWalk };

struct Camera {
  double fov_deg = 110.0;
  double range = 7.0;
  bool panning = false;  ///< the head pans +-50 degrees, once every 4 s
};

struct Scenario {
  Camera camera;
  Noise noise = Noise::Paper;
  Path path = Path::CentreSpot;
  bool odometry = false;
  unsigned seed = 1;
};

std::string describe(const Scenario& s) {
  static const char* noises[] = {"noiseless", "paper noise", "paper noise + outliers"};
  static const char* paths[] = {"centre spot", "touch lines", "goal areas", "random walk"};
  std::ostringstream out;
  out << s.camera.fov_deg << " deg " << s.camera.range << " m" << (s.camera.panning ? " panning" : "") << ", "
      << noises[static_cast<int>(s.noise)] << ", " << paths[static_cast<int>(s.path)] << ", "
      << (s.odometry ? "odometry" : "no odometry") << ", seed " << s.seed;
  return out.str();
}

sim::DetectionNoise detection_noise(Noise noise) {
  sim::DetectionNoise n;
  n.position_noise = noise == Noise::None ? 0.0 : 0.5;
  if (noise == Noise::PaperWithOutliers) {
    n.misclassification_rate = 0.05;
    n.false_positive_rate = 0.3;
    n.miss_rate = 0.1;
  }
  return n;
}

sim::Trajectory make_path(Path path, unsigned seed) {
  sim::TrajectoryConfig config;
  config.enter_from_touch_line = false;  // starts on the lap, from a known pose
  config.seed = seed;
  switch (path) {
    case Path::CentreSpot:  // a bow tie whose two diagonals cross at the centre spot
      return sim::Trajectory({{-3.0, -1.5}, {3.0, 1.5}, {3.0, -1.5}, {-3.0, 1.5}}, config);
    case Path::TouchLines:  // along both touch lines, 0.7 m inside
      return sim::Trajectory({{-5.5, -3.8}, {5.5, -3.8}, {5.5, 3.8}, {-5.5, 3.8}}, config);
    case Path::GoalAreas:  // across both goal areas, parallel to the goal lines
      return sim::Trajectory({{-6.4, -2.5}, {-6.4, 2.5}, {6.4, 2.5}, {6.4, -2.5}}, config);
    case Path::RandomWalk:
      break;
  }
  return sim::Trajectory::make(sim::TrajectoryShape::RandomWalk, adult_map().dimensions(), config);
}

/// What a run gave: frames, how many were localized and how many of those correctly, and the
/// squared position errors of all localized frames. What a user reads is scored: without odometry
/// the accepted fix of each frame, with odometry the fused pose after each frame (every frame once
/// the filter runs; a fused pose far from the truth counts as localized, not correct).
struct Score {
  int frames = 0, localized = 0, correct = 0;
  double squared_error_sum = 0.0;
  double worst_error = 0.0;  ///< [m] of a localized frame
  double rmse() const { return localized ? std::sqrt(squared_error_sum / localized) : 0.0; }
};

/// A fix is correct when it is where the robot is: within 1 m and 0.5 rad (the right matching; the
/// paper's noise alone moves a correct fix by 0.3 m on average, more with two landmarks).
bool is_correct(const Pose2& fix, const Pose2& truth) {
  return position_distance(fix, truth) <= 1.0 && heading_distance(fix, truth) <= 0.5;
}

struct Recording {
  struct Frame {
    double t;
    Pose2 truth;
    std::vector<Observation> observations;
  };
  struct OdometrySample {
    double t;
    Odometry odometry;
  };
  std::vector<Frame> frames;
  std::vector<OdometrySample> odometry;  ///< empty without odometry
  Pose2 start;
};

/// 40 s at 20 Hz frames and 100 Hz odometry. A panning head turns the camera, not the body: the
/// frame is observed from the camera's heading and expressed in the body frame.
Recording record(const Scenario& s) {
  const sim::Trajectory trajectory = make_path(s.path, s.seed);
  sim::CameraModel camera;
  camera.fov_rad = s.camera.fov_deg * M_PI / 180.0;
  camera.max_range = s.camera.range;
  const sim::DetectionNoise noise = detection_noise(s.noise);
  std::mt19937 rng(1000u * s.seed + 7u);
  Recording rec;
  rec.start = trajectory.at(0.0).pose;
  for (int step = 0; step <= 4000; ++step) {
    const double t = step * 0.01;
    const sim::TrajectorySample truth = trajectory.at(t);
    if (s.odometry) rec.odometry.push_back({t, sim::noisy_odometry(truth.velocity, 0.01, {}, rng)});
    if (step % 5 != 0) continue;
    const double pan = s.camera.panning ? 50.0 * M_PI / 180.0 * std::sin(2.0 * M_PI * t / 4.0) : 0.0;
    const Pose2 camera_pose{truth.pose.x, truth.pose.y, truth.pose.theta + pan};
    std::vector<Observation> observations =
        sim::observations_of(sim::observe(adult_map(), camera_pose, camera, noise, rng));
    const Eigen::Rotation2Dd camera_to_body(pan);
    for (Observation& o : observations) o.p_body = camera_to_body * o.p_body;
    rec.frames.push_back({t, truth.pose, std::move(observations)});
  }
  return rec;
}

Score localize(const Recording& rec, const Scenario& s, bool tracker_on, bool trace) {
  TrackerConfig tracker;
  tracker.enabled = tracker_on;
  tracker.detection_noise = detection_noise(s.noise).position_noise;  // a configured fact
  FusedLocalizer localizer(adult_map(), IlmConfig{}, tracker, s.odometry ? FusionMode::On : FusionMode::Off);
  // The prior is 0.3 m and 0.1 rad off at the start.
  const Pose2 start{rec.start.x + 0.3 * M_SQRT1_2, rec.start.y - 0.3 * M_SQRT1_2, rec.start.theta + 0.1};
  localizer.set_pose(start, Eigen::Vector3d(0.09, 0.09, 0.01).asDiagonal(), 0.0);
  Score score;
  std::size_t next_odometry = 0;
  for (const Recording::Frame& frame : rec.frames) {
    for (; next_odometry < rec.odometry.size() && rec.odometry[next_odometry].t <= frame.t; ++next_odometry)
      localizer.add_odometry(rec.odometry[next_odometry].t, rec.odometry[next_odometry].odometry);
    const TrackUpdate& u = localizer.add_frame(frame.t, frame.observations);
    ++score.frames;
    std::optional<Pose2> output;
    if (s.odometry)
      output = localizer.fused_pose();
    else if (u.accepted && u.result.ok())
      output = u.result.pose;
    if (trace)
      std::cout << (tracker_on ? "tracker " : "plain   ") << frame.t << " n " << frame.observations.size()
                << " " << to_string(u.result.status) << " in " << u.result.inliers << " err "
                << u.result.mean_error << " " << to_string(u.state) << (u.accepted ? " accepted" : "")
                << " fix e " << position_distance(u.result.pose, frame.truth) << " out e "
                << (output ? position_distance(*output, frame.truth) : -1.0) << " h "
                << (output ? heading_distance(*output, frame.truth) : -1.0) << "\n";
    if (!output) continue;
    ++score.localized;
    score.correct += is_correct(*output, frame.truth) ? 1 : 0;
    const double e = position_distance(*output, frame.truth);
    score.squared_error_sum += e * e;
    score.worst_error = std::max(score.worst_error, e);
  }
  return score;
}

std::vector<Scenario> sweep() {
  int seeds = 1, first_seed = 1;
  if (const char* env = std::getenv("ILM_SWEEP_SEEDS")) seeds = std::max(1, std::atoi(env));
  if (const char* env = std::getenv("ILM_SWEEP_SEED_OFFSET")) first_seed += std::max(0, std::atoi(env));
  std::vector<Scenario> scenarios;
  for (const double fov : {50.0, 80.0, 110.0})
    for (const double range : {4.0, 8.0})
      for (const bool panning : {false, true})
        for (const Noise noise : {Noise::None, Noise::Paper, Noise::PaperWithOutliers})
          for (const Path path : {Path::CentreSpot, Path::TouchLines, Path::GoalAreas, Path::RandomWalk})
            for (const bool odometry : {false, true})
              for (int seed = first_seed; seed < first_seed + seeds; ++seed)
                scenarios.push_back(
                    {{fov, range, panning}, noise, path, odometry, static_cast<unsigned>(seed)});
  return scenarios;
}

void add(Score& total, const Score& s) {
  total.frames += s.frames;
  total.localized += s.localized;
  total.correct += s.correct;
  total.squared_error_sum += s.squared_error_sum;
  total.worst_error = std::max(total.worst_error, s.worst_error);
}

std::string summary(const Score& s) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << s.correct << " correct of " << s.localized << " localized of "
      << s.frames << " frames, RMSE " << s.rmse() << " m";
  return out.str();
}

// Over the whole sweep the tracker localizes more frames correctly than plain ILM, with a lower
// RMSE; the scenarios where it does worse are listed (ILM_SWEEP_ALL=1 lists every scenario). Not
// yet true scenario by scenario: where the camera sees 0-2 landmarks a frame (4 m range) both
// modes lose the robot and which one finds it again is chance, and there the tracker is worse in
// some (docs/tracker-sweep.md has the figures).
TEST(TrackerSweep, BetterThanPlainIlmOverTheSweep) {
  // ILM_SWEEP_ONLY=TEXT runs the scenarios whose description contains TEXT, with a line per frame.
  const char* only = std::getenv("ILM_SWEEP_ONLY");
  const bool trace = only != nullptr, all = std::getenv("ILM_SWEEP_ALL") != nullptr;
  int worse = 0, scenarios = 0;
  Score tracker_total, plain_total;
  for (const Scenario& s : sweep()) {
    if (only && describe(s).find(only) == std::string::npos) continue;
    const Recording rec = record(s);
    const Score tracked = localize(rec, s, true, trace);
    const Score plain = localize(rec, s, false, trace);
    add(tracker_total, tracked);
    add(plain_total, plain);
    ++scenarios;
    // 1 mm of RMSE is below what a scenario of 800 frames can tell apart.
    const bool is_worse = tracked.correct < plain.correct || tracked.rmse() > plain.rmse() + 1e-3;
    worse += is_worse ? 1 : 0;
    if (is_worse || all)
      std::cout << (is_worse ? "worse: " : "       ") << describe(s) << ": tracker " << summary(tracked)
                << "; plain " << summary(plain) << "\n";
  }
  std::cout << "sweep of " << scenarios << " scenarios: tracker " << summary(tracker_total) << "; plain "
            << summary(plain_total) << "; tracker worse in " << worse << "\n";
  EXPECT_GE(tracker_total.correct, plain_total.correct);
  EXPECT_LE(tracker_total.rmse(), plain_total.rmse());
}

// The defects an outside check found, each as it was reported.

/// Both modes on the same frames of `s`, and a line saying how each did.
struct Comparison {
  Score tracked, plain;
  std::string text;
};
Comparison compare(const Scenario& s) {
  const Recording rec = record(s);
  Comparison c{localize(rec, s, true, false), localize(rec, s, false, false), {}};
  c.text = describe(s) + ": tracker " + summary(c.tracked) + "; plain " + summary(c.plain);
  return c;
}

// Noiseless frames through the centre spot, no odometry, the prior 0.3 m and 0.1 rad off: exact
// fixes there were rejected by the mirror test (a pose and its mirror are close in position near the
// centre, and the held heading was not used), then a wrong matching 0.31 m off on average was taken
// and followed, up to 3.4 m from the truth. Every localized frame must be exact. (Noiseless frames
// without odometry draw nothing at random: one run is every run.)
TEST(TrackerDefects, CentreSpotWithoutOdometryNoiseless) {
  const Comparison c = compare({{110.0, 7.0, false}, Noise::None, Path::CentreSpot, false, 1});
  SCOPED_TRACE(c.text);
  EXPECT_LT(c.tracked.worst_error, 1e-6);
  EXPECT_GE(c.tracked.correct, c.plain.correct);
  EXPECT_GE(c.tracked.localized, 0.9 * c.tracked.frames);
}

// The same walk with the paper's noise: plain ILM localized more frames and more accurately.
TEST(TrackerDefects, CentreSpotWithoutOdometryPaperNoise) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    const Comparison c = compare({{110.0, 7.0, false}, Noise::Paper, Path::CentreSpot, false, seed});
    SCOPED_TRACE(c.text);
    EXPECT_GE(c.tracked.correct, c.plain.correct);
    EXPECT_LE(c.tracked.rmse(), c.plain.rmse());
  }
}

// A 58 degree camera on a head panning +-50 degrees (about 3 landmarks a frame), exact points, no
// odometry: the tracker refused two-landmark frames, judged later frames against a stale pose and
// lost the robot for good (4.2 m RMSE) where plain ILM localized 77 % of the frames exactly.
TEST(TrackerDefects, NarrowPanningCameraNoiseless) {
  for (const Path path : {Path::CentreSpot, Path::RandomWalk, Path::GoalAreas}) {
    const Comparison c = compare({{58.0, 7.0, true}, Noise::None, path, false, 1});
    SCOPED_TRACE(c.text);
    EXPECT_LT(c.tracked.worst_error, 1e-6);
    EXPECT_GE(c.tracked.correct, c.plain.correct);
  }
}

// The paper's noise, an 80 degree camera seeing 8 m, no odometry, along the touch lines and across
// the goal areas: the tracker had 1-4 correct frames fewer than plain ILM in most runs. A fix of
// two or three far landmarks lands 1-1.5 m off now and then; taken as the reference, it made the
// motion tests reject the next, correct fix, which plain ILM takes.
TEST(TrackerDefects, NoisyReferenceRejectsTheNextCorrectFix) {
  for (const Path path : {Path::TouchLines, Path::GoalAreas})
    for (const unsigned seed : {1u, 2u, 3u}) {
      const Comparison c = compare({{80.0, 8.0, false}, Noise::Paper, path, false, seed});
      SCOPED_TRACE(c.text);
      EXPECT_GE(c.tracked.correct, c.plain.correct);
      EXPECT_LE(c.tracked.rmse(), c.plain.rmse() + 1e-3);
    }
}

// The same camera on a panning head, a random walk: after 1.5 s without a fix the tracker searched
// the headings and took a fix facing backwards (three landmarks, 0.16 m mean error, the right
// heading's 0.28 m), then rejected every correct fix as a jump from it: 224 frames correct where
// plain ILM had 701.
TEST(TrackerDefects, TurnedHeadingAfterABlindStretch) {
  const Comparison c = compare({{80.0, 8.0, true}, Noise::Paper, Path::RandomWalk, false, 2});
  SCOPED_TRACE(c.text);
  EXPECT_GE(c.tracked.correct, c.plain.correct);
  EXPECT_LE(c.tracked.rmse(), c.plain.rmse() + 1e-3);
}

}  // namespace
}  // namespace ilm
