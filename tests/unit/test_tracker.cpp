// The frame-to-frame tracker: start from the rules' hypotheses, keep the robot through noise,
// misclassification and false detections, and recover from a kidnapping via the lost state.
#include <gtest/gtest.h>

#include <random>

#include "ilm/core/accuracy.hpp"
#include "ilm/core/tracker.hpp"
#include "ilm/sim/camera.hpp"
#include "ilm/sim/trajectory.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

const FieldMap& adult_map() {
  static const FieldMap map = FieldMap::from_dimensions(FieldDimensions::adult_size());
  return map;
}

sim::DetectionNoise hard_noise() {
  sim::DetectionNoise n;  // the paper's +-0.5 m, plus a detector that makes mistakes
  n.misclassification_rate = 0.05;
  n.false_positive_rate = 0.3;
  n.miss_rate = 0.1;
  return n;
}

class TrackerOnTrajectories : public ::testing::TestWithParam<const char*> {};

TEST_P(TrackerOnTrajectories, StaysLocalizedThroughNoiseAndDetectorMistakes) {
  const auto shape = sim::trajectory_shape_from_string(GetParam());
  ASSERT_TRUE(shape.has_value());
  const sim::Trajectory trajectory = sim::Trajectory::make(*shape, adult_map().dimensions(), {});
  Tracker tracker(adult_map(), IlmConfig{}, TrackerConfig{});
  std::mt19937 rng(17);
  AccuracyStats accepted;
  int frames = 0, tracking = 0;
  const double duration = trajectory.entry_duration() + trajectory.lap_duration();
  for (double t = 0.0; t < duration; t += 0.05, ++frames) {
    const Pose2 truth = trajectory.at(t).pose;
    const auto observations = sim::observations_of(sim::observe(adult_map(), truth, {}, hard_noise(), rng));
    const TrackUpdate& u = tracker.update(t, observations);
    if (u.accepted) accepted.add(u.result.pose, truth);
    tracking += u.state == TrackState::Tracking ? 1 : 0;
  }
  // Frame-by-frame ILM with +-0.5 m noise and 4-8 landmarks: about 0.25-0.35 m (DESIGN.md).
  EXPECT_LT(accepted.position_rmse(), 0.45) << GetParam();
  EXPECT_LT(accepted.max_position(), 2.0) << GetParam();
  EXPECT_GT(tracking, frames * 8 / 10) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Shapes, TrackerOnTrajectories,
                         ::testing::Values("rectangle", "c", "x", "zigzag", "random_walk"),
                         [](const auto& test_info) { return std::string(test_info.param); });

TEST(Tracker, RecoversFromAKidnapping) {
  Tracker tracker(adult_map(), IlmConfig{}, TrackerConfig{});
  std::mt19937 rng(23);
  sim::DetectionNoise noise;
  noise.position_noise = 0.2;
  const Pose2 before{-5.0, -2.0, 0.0}, after{-2.0, -0.5, 0.8};  // carried 3.4 m and turned
  tracker.set_pose(before, 0.0);
  double t = 0.0;
  for (int k = 0; k < 20; ++k, t += 0.05)
    tracker.update(t, sim::observations_of(sim::observe(adult_map(), before, {}, noise, rng)));
  ASSERT_EQ(tracker.state(), TrackState::Tracking);
  bool was_lost = false;
  int frames_to_recover = -1;
  for (int k = 0; k < 60; ++k, t += 0.05) {
    const TrackUpdate& u = tracker.update(t, sim::observations_of(sim::observe(adult_map(), after, {}, noise, rng)));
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

TEST(Tracker, FramesWithTooFewLandmarksDoNotMakeItLost) {
  Tracker tracker(adult_map(), IlmConfig{}, TrackerConfig{});
  tracker.set_pose({0.0, 0.0, 0.0}, 0.0);
  const std::vector<Observation> one{{LandmarkType::X, {1.0, 0.0}, 1.0}};
  for (int k = 1; k < 100; ++k) EXPECT_FALSE(tracker.update(0.05 * k, one).accepted);
  EXPECT_EQ(tracker.state(), TrackState::Tracking);
}

TEST(Tracker, RejectsAnImplausibleJump) {
  Tracker tracker(adult_map(), IlmConfig{}, TrackerConfig{});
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

}  // namespace
}  // namespace ilm
