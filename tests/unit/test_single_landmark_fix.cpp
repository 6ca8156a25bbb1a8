// A one-landmark frame's position fix with a fused prior (single_landmark_fix.hpp): exact where
// the prior's heading is right, uncertain along the lever arm only, and refused when the match is
// far or ambiguous; the tracker takes it only with a prior.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "ilm/core/tracking/single_landmark_fix.hpp"
#include "ilm/core/tracking/tracker.hpp"
#include "ilm/sim/camera.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

using test::adult_map;

/// The body-frame observation of landmark `l` from `truth`.
Observation seen_from(const Pose2& truth, const Landmark& l) {
  return {l.type, truth.inverse_transform(l.p_world), 1.0};
}

const Landmark& first_of(LandmarkType type) {
  for (const Landmark& l : adult_map().landmarks())
    if (l.type == type) return l;
  throw std::logic_error("no landmark of that type");
}

TEST(SingleLandmarkFix, PutsTheRobotWhereTheLandmarkSaysWithThePriorsHeading) {
  const Landmark& cross = first_of(LandmarkType::X);
  const Pose2 truth{cross.p_world.x() - 3.0, cross.p_world.y() + 0.5, 0.2};
  const Pose2 prior{truth.x + 0.3, truth.y - 0.2, truth.theta};  // off in position only
  SolveResult fix;
  ASSERT_TRUE(single_landmark_fix(adult_map(), seen_from(truth, cross), prior, 0.3, {}, fix));
  EXPECT_EQ(fix.status, SolveStatus::Ok);
  EXPECT_POSE_NEAR(fix.pose, truth, 1e-9, 1e-12);
  ASSERT_EQ(fix.matches.size(), 1u);
  EXPECT_EQ(fix.matches[0].landmark, cross.id);
  EXPECT_EQ(fix.inliers, 1);
}

// Seen 4 m straight ahead (heading 0), the landmark pins the range (x) to the detection noise; a
// heading error swings the robot sideways (y) by 4 m per radian, and the covariance says so.
TEST(SingleLandmarkFix, IsUncertainAlongTheLeverArmOnly) {
  const Landmark& cross = first_of(LandmarkType::X);
  const Pose2 truth{cross.p_world.x() - 4.0, cross.p_world.y(), 0.0};
  SingleLandmarkConfig config;
  SolveResult fix;
  ASSERT_TRUE(single_landmark_fix(adult_map(), seen_from(truth, cross), truth, 0.3, config, fix));
  const double heading_var = config.heading_sigma * config.heading_sigma;
  EXPECT_NEAR(fix.covariance(0, 0), 0.09, 1e-9);
  EXPECT_NEAR(fix.covariance(1, 1), 0.09 + 16.0 * heading_var, 1e-9);
  EXPECT_NEAR(fix.covariance(2, 2), heading_var, 1e-12);
  EXPECT_NEAR(fix.covariance(1, 2), -4.0 * heading_var, 1e-9);
  EXPECT_TRUE(fix.covariance.isApprox(fix.covariance.transpose()));
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(fix.covariance).eigenvalues().minCoeff(), 0.0);
}

TEST(SingleLandmarkFix, RefusesAMatchBeyondTheGate) {
  const Landmark& cross = first_of(LandmarkType::X);
  const Pose2 truth{cross.p_world.x() - 3.0, cross.p_world.y(), 0.0};
  SolveResult fix;
  EXPECT_FALSE(
      single_landmark_fix(adult_map(), seen_from(truth, cross), {truth.x, truth.y + 1.2, 0.0}, 0.3, {}, fix));
  SingleLandmarkConfig off;
  off.gate = 0.0;
  EXPECT_FALSE(single_landmark_fix(adult_map(), seen_from(truth, cross), truth, 0.3, off, fix));
}

// Halfway between the two posts of a goal (2.6 m apart) either post fits as well: no fix.
TEST(SingleLandmarkFix, RefusesAnAmbiguousMatch) {
  const Landmark& post = first_of(LandmarkType::GoalPost);
  const Landmark* other = nullptr;
  for (const Landmark& l : adult_map().landmarks())
    if (l.type == LandmarkType::GoalPost && l.id != post.id &&
        std::abs(l.p_world.x() - post.p_world.x()) < 1e-9)
      other = &l;
  ASSERT_NE(other, nullptr);
  const Eigen::Vector2d middle = (post.p_world + other->p_world) / 2.0;
  const Pose2 prior{middle.x() + (post.p_world.x() > 0 ? -3.0 : 3.0), middle.y(),
                    post.p_world.x() > 0 ? 0.0 : M_PI};
  const Observation at_middle{LandmarkType::GoalPost, prior.inverse_transform(middle), 1.0};
  SingleLandmarkConfig wide;
  wide.gate = 2.0;
  SolveResult fix;
  EXPECT_FALSE(single_landmark_fix(adult_map(), at_middle, prior, 0.3, wide, fix));
  wide.separation = 0.0;
  EXPECT_TRUE(single_landmark_fix(adult_map(), at_middle, prior, 0.3, wide, fix));
}

// The tracker uses it only when a fused prior vouches for the heading.
TEST(SingleLandmarkFix, TheTrackerTakesItWithAPriorOnly) {
  const Landmark& cross = first_of(LandmarkType::X);
  const Pose2 truth{cross.p_world.x() - 3.0, cross.p_world.y() + 0.5, 0.2};
  const Pose2 prior{truth.x + 0.3, truth.y - 0.2, truth.theta};
  const std::vector<Observation> frame{seen_from(truth, cross)};
  Tracker with_prior(adult_map(), IlmConfig{}, TrackerConfig{});
  with_prior.set_pose(prior, 0.0);
  const TrackUpdate& u = with_prior.update(0.05, frame, &prior);
  EXPECT_TRUE(u.accepted);
  EXPECT_POSE_NEAR(u.result.pose, truth, 1e-9, 1e-12);

  Tracker without(adult_map(), IlmConfig{}, TrackerConfig{});
  without.set_pose(prior, 0.0);
  EXPECT_FALSE(without.update(0.05, frame).accepted);
}

// After a kidnapping the fused prior is wrong; a single landmark that happens to match near it
// must not keep the tracker from counting the frames that contradict it.
TEST(SingleLandmarkFix, DoesNotHideAKidnappingFromTheTracker) {
  const Pose2 carried_to{4.0, 0.5, 0.3};
  const Landmark& cross = first_of(LandmarkType::X);
  const Pose2 facing_cross{cross.p_world.x() - 3.0, cross.p_world.y(), 0.0};
  const Observation matches_near_prior = seen_from(facing_cross, cross);
  const Pose2 prior_at_cross = facing_cross;  // the prior the fusion keeps handing over
  std::mt19937 rng(5);
  sim::DetectionNoise none;
  none.position_noise = 0.0;
  const auto contradicting = sim::observations_of(sim::observe(adult_map(), carried_to, {}, none, rng));
  ASSERT_GE(contradicting.size(), 3u);
  TrackerConfig config;
  Tracker tracker(adult_map(), IlmConfig{}, config);
  tracker.set_pose(prior_at_cross, 0.0);
  double t = 0.0;
  int single_fixes = 0;
  for (int k = 0; k < config.lost_after_rejections && tracker.state() == TrackState::Tracking; ++k) {
    t += 0.05;
    EXPECT_FALSE(tracker.update(t, contradicting, &prior_at_cross).accepted);
    t += 0.05;
    single_fixes += tracker.update(t, {matches_near_prior}, &prior_at_cross).accepted ? 1 : 0;
  }
  EXPECT_GT(single_fixes, 0);
  EXPECT_EQ(tracker.state(), TrackState::Lost);
}

}  // namespace
}  // namespace ilm
