// The frame-to-frame tracker: start from the rules' hypotheses, keep the robot through noise,
// misclassification and false detections, and recover from a kidnapping via the lost state.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <optional>
#include <random>

#include "ilm/core/estimation/iterative_solver.hpp"
#include "ilm/core/evaluation/accuracy.hpp"
#include "ilm/core/fused_localizer.hpp"
#include "ilm/core/tracking/tracker.hpp"
#include "ilm/sim/camera.hpp"
#include "ilm/sim/odometry.hpp"
#include "ilm/sim/trajectory.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

using test::adult_map;

sim::DetectionNoise hard_noise() {
  sim::DetectionNoise n;  // the paper's +-0.5 m, plus a detector that makes mistakes
  n.misclassification_rate = 0.05;
  n.false_positive_rate = 0.3;
  n.miss_rate = 0.1;
  return n;
}

/// Runs a trajectory at 20 Hz frames and 100 Hz odometry with the paper's noise; returns the error
/// statistics of the fused pose (or of the accepted ILM poses when fusion is off).
struct RunStats {
  AccuracyStats error;
  int frames = 0, tracking = 0;
};

RunStats run_trajectory(const std::string& shape_name, const sim::DetectionNoise& noise, FusionMode fusion,
                        unsigned seed) {
  const auto shape = sim::trajectory_shape_from_string(shape_name);
  EXPECT_TRUE(shape.has_value());
  const sim::Trajectory trajectory = sim::Trajectory::make(*shape, adult_map().dimensions(), {});
  FusedLocalizer localizer(adult_map(), IlmConfig{}, TrackerConfig{}, fusion);
  std::mt19937 rng(seed);
  RunStats stats;
  const double duration = trajectory.entry_duration() + trajectory.lap_duration();
  for (int step = 0; step * 0.01 < duration; ++step) {
    const double t = step * 0.01;
    const sim::TrajectorySample truth = trajectory.at(t);
    localizer.add_odometry(t, sim::noisy_odometry(truth.velocity, 0.01, {}, rng));
    if (step % 5 != 0) continue;
    const TrackUpdate& u =
        localizer.add_frame(t, sim::observations_of(sim::observe(adult_map(), truth.pose, {}, noise, rng)));
    ++stats.frames;
    stats.tracking += u.state == TrackState::Tracking ? 1 : 0;
    if (fusion == FusionMode::Off) {
      if (u.accepted) stats.error.add(u.result.pose, truth.pose);
    } else if (const auto fused = localizer.fused_pose()) {
      stats.error.add(*fused, truth.pose);
    }
  }
  return stats;
}

class FusedOnTrajectories : public ::testing::TestWithParam<const char*> {};

// With odometry (the paper's framework), a detector that misclassifies, invents and misses
// landmarks does not lose the robot on any of the simulator's trajectories.
TEST_P(FusedOnTrajectories, StaysLocalizedThroughDetectorMistakes) {
  const RunStats stats = run_trajectory(GetParam(), hard_noise(), FusionMode::On, 17);
  EXPECT_GE(stats.error.count(), stats.frames * 95 / 100) << GetParam();
  EXPECT_LT(stats.error.position_rmse(), 0.3) << GetParam();
  EXPECT_LT(stats.error.max_position(), 1.2) << GetParam();
  EXPECT_LT(stats.error.heading_rmse(), 0.1) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Shapes, FusedOnTrajectories,
                         ::testing::Values("rectangle", "c", "x", "zigzag", "random_walk"),
                         [](const auto& test_info) { return std::string(test_info.param); });

// Frame by frame, without odometry, on the paper's simulated rectangle with its +-0.5 m noise:
// about 0.3 m (docs/accuracy.md). (Without odometry a robot that turns while it sees fewer than
// two landmarks can lose its heading; docs/algorithm.md, "Limits".)
TEST(Tracker, FrameByFrameOnThePapersRectangle) {
  const RunStats stats = run_trajectory("rectangle", sim::DetectionNoise{}, FusionMode::Off, 19);
  EXPECT_GE(stats.error.count(), stats.frames * 85 / 100);
  EXPECT_LT(stats.error.position_rmse(), 0.4);
  EXPECT_GT(stats.tracking, stats.frames * 9 / 10);
}

TEST(Tracker, RecoversFromAKidnapping) {
  Tracker tracker(adult_map(), IlmConfig{}, TrackerConfig{});
  std::mt19937 rng(23);
  sim::DetectionNoise noise;
  noise.position_noise = 0.2;
  const Pose2 before{-5.0, -2.0, 0.0}, after{-2.0, 1.0, -0.4};  // carried 4.2 m and turned
  // Relocalization needs a frame with more than five landmarks (paper, "Global Localization").
  int visible = 0;
  for (const Landmark& l : adult_map().landmarks()) visible += sim::is_visible({}, after, l.p_world) ? 1 : 0;
  ASSERT_GT(visible, 5);
  tracker.set_pose(before, 0.0);
  double t = 0.0;
  for (int k = 0; k < 20; ++k, t += 0.05)
    tracker.update(t, sim::observations_of(sim::observe(adult_map(), before, {}, noise, rng)));
  ASSERT_EQ(tracker.state(), TrackState::Tracking);
  bool was_lost = false;
  int frames_to_recover = -1;
  for (int k = 0; k < 60; ++k, t += 0.05) {
    const TrackUpdate& u =
        tracker.update(t, sim::observations_of(sim::observe(adult_map(), after, {}, noise, rng)));
    was_lost = was_lost || u.state == TrackState::Lost;
    if (was_lost && u.accepted && position_distance(u.result.pose, after) < 0.5) {
      frames_to_recover = k;
      break;
    }
  }
  EXPECT_TRUE(was_lost);
  ASSERT_GE(frames_to_recover, 0) << "never recovered";
  EXPECT_LT(frames_to_recover, 20);
  ASSERT_TRUE(tracker.pose().has_value());
  EXPECT_POSE_NEAR(*tracker.pose(), after, 0.5, 0.2);
}

// Pushed or carried a metre or two and turned, anywhere on the field: the whole-field search finds
// the pose and its mirror through the centre spot equally good (the field is point-symmetric), and
// the tracker must take the one nearer where it was, never the mirror. 24 kidnaps, none tuned on.
TEST(Tracker, AfterAShortKidnapItTakesThePoseNotItsMirror) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> along(-5.5, 5.5), across(-3.5, 3.5), heading(-M_PI, M_PI),
      distance(1.0, 2.0);
  sim::DetectionNoise noise;
  noise.position_noise = 0.2;
  int kidnaps = 0, recovered = 0;
  while (kidnaps < 24) {
    const Pose2 before{along(rng), across(rng), heading(rng)};
    const double d = distance(rng), direction = heading(rng);
    const Pose2 after{before.x + d * std::cos(direction), before.y + d * std::sin(direction), heading(rng)};
    // Near the centre spot a pose and its mirror are close: the rules' hypotheses decide there.
    if (std::hypot(after.x, after.y) < 2.0 || std::abs(after.x) > 6.0 || std::abs(after.y) > 4.0) continue;
    int visible = 0;
    for (const Landmark& l : adult_map().landmarks())
      visible += sim::is_visible({}, after, l.p_world) ? 1 : 0;
    if (visible <= 7) continue;  // relocalization needs more than five matches (paper, "Global Localization")
    ++kidnaps;
    Tracker tracker(adult_map(), IlmConfig{}, TrackerConfig{});
    tracker.set_pose(before, 0.0);
    double t = 0.0;
    for (int k = 0; k < 10; ++k, t += 0.05)
      tracker.update(t, sim::observations_of(sim::observe(adult_map(), before, {}, noise, rng)));
    const Pose2 mirror = mirrored_through_centre(after);
    bool back = false;
    for (int k = 0; k < 60 && !back; ++k, t += 0.05) {
      const TrackUpdate& u =
          tracker.update(t, sim::observations_of(sim::observe(adult_map(), after, {}, noise, rng)));
      if (!u.accepted) continue;
      ASSERT_GT(position_distance(u.result.pose, mirror), 1.0)
          << "kidnap " << kidnaps << " took the mirror of (" << after.x << ", " << after.y << ", "
          << after.theta << ") at frame " << k;
      back = position_distance(u.result.pose, after) < 0.5;
    }
    recovered += back ? 1 : 0;
  }
  // A short move is sometimes taken for a walk onto a wrong matching nearby; those stay out of
  // the 3 s (the running system's fusion and teammates see them later: test_game_recovery).
  EXPECT_GE(recovered, 20) << "of 24 kidnaps";
}

/// A robot carried across the field without notice: it stood at `before`, now stands at `after`,
/// whose mirror may lie nearer `before` than `after` does. Returns whether the tracker, with
/// `teammates` standing where they are, took the mirror (nullopt: neither within 3 s).
std::optional<bool> takes_the_mirror_after_a_long_carry(const Pose2& before, const Pose2& after,
                                                        const std::vector<Eigen::Vector2d>& teammates,
                                                        std::mt19937& rng) {
  sim::DetectionNoise noise;
  noise.position_noise = 0.2;
  Tracker tracker(adult_map(), IlmConfig{}, TrackerConfig{});
  tracker.set_pose(before, 0.0);
  tracker.set_teammates(teammates);
  double t = 0.0;
  for (int k = 0; k < 10; ++k, t += 0.05)
    tracker.update(t, sim::observations_of(sim::observe(adult_map(), before, {}, noise, rng)));
  for (int k = 0; k < 60; ++k, t += 0.05) {
    const TrackUpdate& u =
        tracker.update(t, sim::observations_of(sim::observe(adult_map(), after, {}, noise, rng)));
    if (!u.accepted) continue;
    if (position_distance(u.result.pose, after) < 0.5) return false;
    if (position_distance(u.result.pose, mirrored_through_centre(after)) < 0.5) return true;
  }
  return std::nullopt;
}

TEST(Tracker, CarriedAcrossTheFieldItTakesThePoseNotTheMirrorATeammateStandsOn) {
  // The whole-field search cannot tell `after` from its mirror; the last pose prefers the mirror
  // (nearer it). A teammate that shares a sharp pose on the mirror's spot rules the mirror out:
  // two robots do not stand in one place. Without the teammate (the control) the mirror is taken.
  std::mt19937 rng(47);
  std::uniform_real_distribution<double> along(-5.5, 5.5), across(-3.5, 3.5), heading(-M_PI, M_PI),
      offset(-0.8, 0.8), mate_error(-0.1, 0.1);
  int carries = 0, mirror_without = 0, mirror_with = 0, right_without = 0, right_with = 0;
  while (carries < 16) {
    const Pose2 after{along(rng), across(rng), heading(rng)};
    if (std::hypot(after.x, after.y) < 2.5) continue;  // near the centre spot the two are close
    int visible = 0;
    for (const Landmark& l : adult_map().landmarks())
      visible += sim::is_visible({}, after, l.p_world) ? 1 : 0;
    if (visible <= 7) continue;
    const Pose2 mirror = mirrored_through_centre(after);
    const Pose2 before{mirror.x + offset(rng), mirror.y + offset(rng), heading(rng)};
    if (std::abs(before.x) > 5.5 || std::abs(before.y) > 3.5) continue;
    ++carries;
    const Eigen::Vector2d mate = mirror.translation() + Eigen::Vector2d(mate_error(rng), mate_error(rng));
    const std::optional<bool> without = takes_the_mirror_after_a_long_carry(before, after, {}, rng);
    const std::optional<bool> with = takes_the_mirror_after_a_long_carry(before, after, {mate}, rng);
    mirror_without += without.value_or(false) ? 1 : 0;
    mirror_with += with.value_or(false) ? 1 : 0;
    right_without += without.has_value() && !*without ? 1 : 0;
    right_with += with.has_value() && !*with ? 1 : 0;
  }
  // The rest (with the teammate, 6 of 16 at seed 47) took a wrong matching near the mirror but
  // 0.5 m or more from it: beyond teammate_clearance, which the team rule cannot tell apart.
  std::printf("16 carries: mirror taken %d without the teammate, %d with it; the pose %d and %d\n",
              mirror_without, mirror_with, right_without, right_with);
  EXPECT_GE(mirror_without, 12) << "of 16 carries: the control, without the teammate";
  EXPECT_LE(mirror_with, 2) << "of 16 carries, with a teammate on the mirror's spot";
  EXPECT_GE(right_with, right_without + 6) << "of 16 carries";
}

TEST(Tracker, ATeammateBesideTheRobotDoesNotPushItToTheMirror) {
  // The team rule must never make a relocalization worse: a teammate standing 0.35 m beside the
  // robot's true pose (closer than any rule would like, but beyond teammate_clearance) changes
  // nothing, and one on the true pose itself with its mirror free is the only case the rule acts.
  std::mt19937 rng(53);
  const Pose2 after{3.0, 1.5, 0.3};
  const Pose2 before{after.x - 1.0, after.y + 0.5, -0.5};  // a short push: the last pose says `after`
  const Eigen::Vector2d beside = after.translation() + Eigen::Vector2d(0.35, 0.0);
  EXPECT_EQ(takes_the_mirror_after_a_long_carry(before, after, {}, rng), std::optional<bool>(false));
  EXPECT_EQ(takes_the_mirror_after_a_long_carry(before, after, {beside}, rng), std::optional<bool>(false));
  // Teammates on both candidates say nothing: the last pose decides as without them.
  const Eigen::Vector2d on_mirror = mirrored_through_centre(after).translation();
  EXPECT_EQ(takes_the_mirror_after_a_long_carry(before, after, {after.translation(), on_mirror}, rng),
            std::optional<bool>(false));
}

TEST(Tracker, FramesWithTooFewLandmarksDoNotMakeItLost) {
  Tracker tracker(adult_map(), IlmConfig{}, TrackerConfig{});
  tracker.set_pose({0.0, 0.0, 0.0}, 0.0);
  const std::vector<Observation> one{{LandmarkType::X, {1.0, 0.0}, 1.0}};
  for (int k = 1; k < 100; ++k) EXPECT_FALSE(tracker.update(0.05 * k, one).accepted);
  EXPECT_EQ(tracker.state(), TrackState::Tracking);
}

TEST(Tracker, RejectsAnImplausibleJump) {
  TrackerConfig exact;
  exact.detection_noise = 0.0;  // the frame is noiseless: margins for the estimate alone
  Tracker tracker(adult_map(), IlmConfig{}, exact);
  tracker.set_pose({-5.0, -2.0, 0.0}, 0.0);
  std::mt19937 rng(2);
  sim::DetectionNoise none;
  none.position_noise = 0.0;
  // The frame fits a pose 1.5 m away perfectly, but the robot cannot walk 1.5 m in 50 ms.
  const auto frame = sim::observations_of(sim::observe(adult_map(), {-3.5, -2.0, 0.0}, {}, none, rng));
  const TrackUpdate& u = tracker.update(0.05, frame);
  EXPECT_FALSE(u.accepted);
  EXPECT_TRUE(u.implausible_jump);
  EXPECT_POSE_NEAR(*tracker.pose(), (Pose2{-5.0, -2.0, 0.0}), 1e-12, 1e-12);
}

// The field is point-symmetric, so a fix whose mirror is nearer the prior is taken for the mirror's;
// near the centre spot a pose and its mirror are close in position but half a turn apart. Measured
// by position alone, this correct fix (0.35 m from the prior, its mirror 0.25 m) was rejected.
TEST(Tracker, TakesAFixNearTheCentreSpotWhoseMirrorIsCloseInPositionOnly) {
  TrackerConfig config;
  config.prior_gate = 0.0;  // the margins alone decide
  Tracker tracker(adult_map(), IlmConfig{}, config);
  std::mt19937 rng(3);
  sim::DetectionNoise none;
  none.position_noise = 0.0;
  const Pose2 truth{0.3, 0.0, 0.0}, prior{-0.05, 0.0, 0.0};
  ASSERT_LT(position_distance(mirrored_through_centre(truth), prior), position_distance(truth, prior));
  tracker.set_pose(prior, 0.0);
  const TrackUpdate& u =
      tracker.update(0.05, sim::observations_of(sim::observe(adult_map(), truth, {}, none, rng)), &prior);
  EXPECT_TRUE(u.accepted);
  EXPECT_POSE_NEAR(u.result.pose, truth, 1e-6, 1e-6);
}

/// A noiseless frame of four landmarks at `truth` (near the touch line, looking along it), the
/// direction (x, y, theta) its fit is least sure of and the position direction across it, both
/// scaled to 0.8 m of position: beyond the 0.6 m jump margin.
struct PoorGeometry {
  Pose2 truth{0.0, -3.0, -3.0};
  std::vector<Observation> frame;
  Eigen::Vector3d weak, strong;
  Eigen::Matrix3d covariance;
};

PoorGeometry poor_geometry() {
  PoorGeometry g;
  std::mt19937 rng(1);
  sim::DetectionNoise none;
  none.position_noise = 0.0;
  g.frame = sim::observations_of(sim::observe(adult_map(), g.truth, {}, none, rng));
  const SolveResult fit = IterativeSolver(adult_map(), IlmConfig{}).solve(g.frame, g.truth);
  EXPECT_TRUE(fit.ok());
  g.covariance = fit.covariance;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(fit.covariance);
  g.weak = eigen.eigenvectors().col(2);
  g.weak *= 0.8 / g.weak.head<2>().norm();
  g.strong = Eigen::Vector3d(-g.weak.y(), g.weak.x(), 0.0);  // across it, the heading kept
  return g;
}

Pose2 offset(const Pose2& p, const Eigen::Vector3d& d) {
  return {p.x - d.x(), p.y - d.y(), wrap_angle(p.theta - d.z())};
}

// TrackerConfig::prior_gate: with a fused prior, a fix 0.8 m away along the direction its own
// covariance leaves open is taken (the filter weights it accordingly); the same distance along
// the direction the frame pins down is a contradiction and stays rejected.
TEST(Tracker, TakesAFarFixThatItsCovarianceExplainsAndNoOther) {
  const PoorGeometry g = poor_geometry();
  ASSERT_EQ(g.frame.size(), 4u);
  const double gate = TrackerConfig{}.prior_gate;
  ASSERT_LT(g.weak.dot(g.covariance.ldlt().solve(g.weak)), gate);
  ASSERT_GT(g.strong.dot(g.covariance.ldlt().solve(g.strong)), gate);

  const auto update_from = [&](const Pose2& prior, const TrackerConfig& config) {
    Tracker tracker(adult_map(), IlmConfig{}, config);
    tracker.set_pose(prior, 0.0);
    const TrackUpdate u = tracker.update(0.05, g.frame, &prior);
    return u;
  };
  TrackerConfig exact;
  exact.detection_noise = 0.0;  // the frame is noiseless: margins for the estimate alone
  const TrackUpdate weak = update_from(offset(g.truth, g.weak), exact);
  EXPECT_TRUE(weak.accepted);
  EXPECT_POSE_NEAR(weak.result.pose, g.truth, 1e-6, 1e-6);

  TrackerConfig margins_only = exact;
  margins_only.prior_gate = 0.0;
  EXPECT_FALSE(update_from(offset(g.truth, g.weak), margins_only).accepted);

  const TrackUpdate strong = update_from(offset(g.truth, g.strong), exact);
  EXPECT_FALSE(strong.accepted);
  EXPECT_TRUE(strong.implausible_jump);
}

}  // namespace
}  // namespace ilm
