// InOrderEkfFusion, the EKF ilm-localize fuses a log with by default (paper, "Filtering"): fed in
// stamp order it is a plain PoseEkf predicted to every event; advance_to() predicts with the held
// velocity; a late estimate corrects the newest state (what EkfFusion's history exists to avoid);
// the gate and its reset are PoseEkf's; non-finite input is refused.
#include <gtest/gtest.h>

#include <limits>

#include "fusion_test_helpers.hpp"
#include "ilm/core/fusion/in_order_ekf_fusion.hpp"

namespace ilm {
namespace {

using test::WalkEvent;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Eigen::Matrix3d kR = Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal();

TEST(InOrderEkfFusion, InStampOrderItIsAPlainEkfPredictedToEveryEvent) {
  const auto events = test::curving_walk(3.0, 0.05, 0.1);
  InOrderEkfFusion fusion;
  for (const WalkEvent& e : events) {
    if (e.is_estimate) {
      const FusionOutcome o = fusion.add_estimate(e.t, e.z, kR);
      EXPECT_TRUE(o == FusionOutcome::Applied || o == FusionOutcome::Reset) << "t = " << e.t;
    } else {
      EXPECT_EQ(fusion.add_odometry(e.t, e.u), FusionOutcome::Predicted);
    }
  }
  const PoseEkf ekf = test::stamp_order_ekf(events, kR);
  ASSERT_TRUE(fusion.initialized());
  EXPECT_POSE_NEAR(fusion.pose(), ekf.pose(), 0.0, 0.0);
  EXPECT_EQ(fusion.covariance(), ekf.covariance());
  EXPECT_DOUBLE_EQ(fusion.time(), events.back().t);
}

TEST(InOrderEkfFusion, AdvanceToPredictsWithTheHeldVelocity) {
  InOrderEkfFusion fusion;
  EXPECT_EQ(fusion.time(), -std::numeric_limits<double>::infinity());
  fusion.reset({0.0, 0.0, 0.0}, kR, 0.0);
  ASSERT_EQ(fusion.add_odometry(0.0, {1.0, 0.0, 0.0}), FusionOutcome::Predicted);
  fusion.advance_to(0.5);
  EXPECT_POSE_NEAR(fusion.pose(), (Pose2{0.5, 0.0, 0.0}), 1e-12, 1e-12);
  EXPECT_DOUBLE_EQ(fusion.time(), 0.5);
  fusion.advance_to(0.3);  // not newer: nothing
  EXPECT_POSE_NEAR(fusion.pose(), (Pose2{0.5, 0.0, 0.0}), 1e-12, 1e-12);
  EXPECT_DOUBLE_EQ(fusion.time(), 0.5);
}

TEST(InOrderEkfFusion, ALateEstimateCorrectsTheNewestState) {
  // The robot walked 1 m; an estimate of 0.705 s saying x = 0.705 is right for its stamp, but here
  // it pulls the state back (EkfFusion places it at its stamp and stays at 1 m).
  InOrderEkfFusion fusion;
  ASSERT_EQ(fusion.add_estimate(0.0, {0.0, 0.0, 0.0}, kR), FusionOutcome::Reset);
  for (int k = 0; k <= 100; ++k) fusion.add_odometry(0.01 * k, {1.0, 0.0, 0.0});
  EXPECT_NEAR(fusion.pose().x, 1.0, 1e-9);
  ASSERT_EQ(fusion.add_estimate(0.705, {0.705, 0.0, 0.0}, kR), FusionOutcome::Applied);
  EXPECT_LT(fusion.pose().x, 0.9);
  EXPECT_DOUBLE_EQ(fusion.time(), 1.0);
}

TEST(InOrderEkfFusion, GatesAFarEstimateAndResetsAfterRepeatedRejections) {
  EkfConfig config;
  config.reset_after_rejections = 3;
  InOrderEkfFusion fusion(config);
  fusion.add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(fusion.add_estimate(0.1 * (i + 1), {10.0, 0.0, 0.0}, kR), FusionOutcome::Gated);
    EXPECT_POSE_NEAR(fusion.pose(), (Pose2{0.0, 0.0, 0.0}), 0.0, 0.0);
  }
  EXPECT_EQ(fusion.add_estimate(0.4, {10.0, 0.0, 0.0}, kR), FusionOutcome::Reset);
  EXPECT_POSE_NEAR(fusion.pose(), (Pose2{10.0, 0.0, 0.0}), 0.0, 0.0);
}

TEST(InOrderEkfFusion, RestoreTakesThePoseAsItIs) {
  InOrderEkfFusion fusion;
  fusion.add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  fusion.add_odometry(0.0, {1.0, 0.0, 0.0});
  // 12 m from the state: an estimate would be gated, a restore is taken at its stamp.
  EXPECT_EQ(fusion.restore(0.5, {12.0, 0.0, 0.0}, kR), FusionOutcome::Reset);
  EXPECT_POSE_NEAR(fusion.pose(), (Pose2{12.0, 0.0, 0.0}), 0.0, 0.0);
  EXPECT_EQ(fusion.covariance(), kR);
  EXPECT_DOUBLE_EQ(fusion.time(), 0.5);
  fusion.add_odometry(1.0, {1.0, 0.0, 0.0});
  EXPECT_NEAR(fusion.pose().x, 12.5, 1e-12) << "the odometry held before the restore goes on";
}

TEST(InOrderEkfFusion, NonFiniteInputIsRefusedAndLeavesTheStateAlone) {
  InOrderEkfFusion fusion;
  fusion.add_estimate(0.0, {1.0, 2.0, 0.5}, kR);
  fusion.add_odometry(0.0, {0.3, 0.0, 0.0});
  const Pose2 before = fusion.pose();
  const Eigen::Matrix3d cov_before = fusion.covariance();
  EXPECT_EQ(fusion.add_odometry(0.1, {kNaN, 0.0, 0.0}), FusionOutcome::Invalid);
  EXPECT_EQ(fusion.add_odometry(kNaN, {0.0, 0.0, 0.0}), FusionOutcome::Invalid);
  EXPECT_EQ(fusion.add_estimate(0.0, {kNaN, 2.0, 0.5}, kR), FusionOutcome::Invalid);
  EXPECT_EQ(fusion.add_estimate(kNaN, {1.0, 2.0, 0.5}, kR), FusionOutcome::Invalid);
  Eigen::Matrix3d nan_r = kR;
  nan_r(1, 1) = kNaN;
  EXPECT_EQ(fusion.add_estimate(0.0, {1.0, 2.0, 0.5}, nan_r), FusionOutcome::Invalid);
  EXPECT_EQ(fusion.restore(0.0, {1.0, kNaN, 0.5}, kR), FusionOutcome::Invalid);
  EXPECT_POSE_NEAR(fusion.pose(), before, 0.0, 0.0);
  EXPECT_EQ(fusion.covariance(), cov_before);
  EXPECT_DOUBLE_EQ(fusion.time(), 0.0);
}

}  // namespace
}  // namespace ilm
