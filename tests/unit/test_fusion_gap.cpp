// The PoseFusion contract for time without odometry (a stalled walking engine or state estimator),
// for both filters (EkfFusion, the EKF, and ParticleFusion): a sample's velocity holds for the
// odometry timeout, and for the time beyond it the pose stays where it is while its covariance
// grows by the robot's maximum speed and turn rate, so that the solver's next correct fix is fused
// instead of being gated out as implausible; a rebased timeline grows it likewise.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "ilm/config/localizer_config.hpp"
#include "ilm/core/pose_fusion_factory.hpp"
#include "particle_fusion_helpers.hpp"
#include "temp_dir.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

const Eigen::Matrix3d kR = Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal();
const Odometry kWalk{0.5, 0.0, 0.0};  ///< [m/s] straight along the body x axis

class FusionGap : public ::testing::TestWithParam<FusionFilter> {
 protected:
  std::unique_ptr<PoseFusion> make(const FusionHistoryConfig& history = {}) const {
    PoseFusionConfig config;
    config.filter = GetParam();
    config.history = history;
    return make_pose_fusion(config);
  }
  /// Walks along x at kWalk from t0 for `seconds`: odometry at 100 Hz, an exact fix every 0.1 s.
  static void walk(PoseFusion& fusion, double t0, double seconds) {
    for (int k = 0; k <= static_cast<int>(std::lround(seconds * 100.0)); ++k) {
      const double t = t0 + 0.01 * k;
      ASSERT_EQ(fusion.add_odometry(t, kWalk), FusionOutcome::Predicted) << "t = " << t;
      if (k % 10 == 5) {
        const FusionOutcome o = fusion.add_estimate(t, {kWalk.v_forward * t, 0.0, 0.0}, kR);
        ASSERT_TRUE(o == FusionOutcome::Applied || o == FusionOutcome::Reset) << "t = " << t;
      }
    }
  }
};

TEST_P(FusionGap, TwoSecondsWithoutOdometryGrowTheCovarianceAndTheNextFixPassesTheGate) {
  const FusionHistoryConfig config;  // timeout 0.25 s, 2 m/s, 6 rad/s
  auto fusion = make(config);
  fusion->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  walk(*fusion, 0.0, 2.0);
  const Pose2 before = fusion->pose();
  const Eigen::Matrix3d covariance_before = fusion->covariance();
  ASSERT_NEAR(before.x, 1.0, 0.1);
  // Nothing for 2 s while the robot walks on 1 m; then the source resumes.
  ASSERT_EQ(fusion->add_odometry(4.0, kWalk), FusionOutcome::Predicted) << "the gap is dropped";
  // The velocity held for the timeout (0.125 m), then nothing is known: the pose stays put (the
  // particle cloud spreads by 3.5 m around it, its mean where it was).
  EXPECT_NEAR(fusion->pose().x, before.x + 0.125, 0.05);
  EXPECT_NEAR(fusion->pose().y, before.y, 0.05);
  const double unknown = 2.0 - config.odometry_timeout;
  const double position_variance = std::pow(config.gap_max_speed * unknown, 2);
  // The particle cloud's covariance is a sample of 200: within a few tens of per cent.
  EXPECT_GT(fusion->covariance()(0, 0), covariance_before(0, 0) + 0.7 * position_variance);
  EXPECT_LT(fusion->covariance()(0, 0), covariance_before(0, 0) + 1.3 * position_variance);
  EXPECT_GT(fusion->covariance()(1, 1), 0.7 * position_variance);
  // The EKF's heading variance grows to pi^2; the particles' headings wrap around the circle,
  // nearly uniform: pi^2 / 3.
  EXPECT_GT(fusion->covariance()(2, 2), 0.25 * M_PI * M_PI) << "the heading's grows to the whole circle";
  EXPECT_LT(fusion->covariance()(2, 2), 1.3 * M_PI * M_PI);
  // The solver's fix 1 m ahead of the held pose is taken, and the next ones hold it there.
  EXPECT_EQ(fusion->add_estimate(4.0, {2.0, 0.0, 0.0}, kR), FusionOutcome::Applied);
  walk(*fusion, 4.01, 0.5);
  EXPECT_NEAR(fusion->pose().x, 2.25, 0.1);
  EXPECT_NEAR(fusion->pose().y, 0.0, 0.1);
  EXPECT_NEAR(fusion->pose().theta, 0.0, 0.05);
}

TEST_P(FusionGap, WithoutTheGrowthTheRightFixIsGatedOut) {
  // With no growth, a 3 s gap leaves the state as sure of itself as before, 1.4 m behind: the
  // solver's right fix is refused as implausible (what the stalled pipeline did).
  FusionHistoryConfig config;
  config.gap_max_speed = 0.0;
  config.gap_max_turn_rate = 0.0;
  auto fusion = make(config);
  fusion->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  walk(*fusion, 0.0, 2.0);
  ASSERT_EQ(fusion->add_odometry(5.0, kWalk), FusionOutcome::Predicted);
  EXPECT_EQ(fusion->add_estimate(5.0, {2.5, 0.0, 0.0}, kR), FusionOutcome::Gated);
  // With it, the same fix is taken.
  auto growing = make();
  growing->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  walk(*growing, 0.0, 2.0);
  ASSERT_EQ(growing->add_odometry(5.0, kWalk), FusionOutcome::Predicted);
  EXPECT_EQ(growing->add_estimate(5.0, {2.5, 0.0, 0.0}, kR), FusionOutcome::Applied);
}

TEST_P(FusionGap, AGapWithinTheTimeoutIsBridgedWithTheHeldVelocityAlone) {
  auto fusion = make();
  fusion->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  walk(*fusion, 0.0, 1.0);
  const Eigen::Matrix3d covariance_before = fusion->covariance();
  // 0.2 s without a sample (lost best-effort samples): the held velocity is integrated.
  ASSERT_EQ(fusion->add_odometry(1.2, kWalk), FusionOutcome::Predicted);
  EXPECT_NEAR(fusion->pose().x, 0.6, 0.05);
  // Process noise only: 0.015 m^2/s for 0.2 s.
  EXPECT_LT(fusion->covariance()(0, 0), covariance_before(0, 0) + 0.01);
}

TEST_P(FusionGap, FixesDuringTheGapCorrectAndTheGrowthGoesOnFromThem) {
  // The camera goes on while the odometry stalls: each fix is fused; between two of them the
  // covariance grows by the motion possible in 0.1 s.
  auto fusion = make();
  fusion->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  walk(*fusion, 0.0, 1.0);
  for (int k = 1; k <= 10; ++k) {
    const double t = 1.0 + 0.1 * k;
    const FusionOutcome o = fusion->add_estimate(t, {kWalk.v_forward * t, 0.0, 0.0}, kR);
    EXPECT_TRUE(o == FusionOutcome::Applied) << "t = " << t;
  }
  EXPECT_NEAR(fusion->pose().x, 1.0, 0.1);
  EXPECT_DOUBLE_EQ(fusion->time(), 2.0);
  ASSERT_EQ(fusion->add_odometry(2.01, kWalk), FusionOutcome::Predicted);
}

TEST_P(FusionGap, AFixDeliveredLateIntoTheGapGivesTheStampOrderResult) {
  // The growth is part of the replayed step: an estimate placed into the gap after the odometry
  // that ended it gives the same state as one that arrived first.
  auto in_order = make(), late = make();
  for (PoseFusion* f : {in_order.get(), late.get()}) {
    f->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
    walk(*f, 0.0, 1.0);
  }
  // (An estimate more than max_estimate_lead after every event is refused: 1.4 s, not later.)
  ASSERT_EQ(in_order->add_estimate(1.4, {0.8, 0.1, 0.05}, kR), FusionOutcome::Applied);
  in_order->add_odometry(2.5, kWalk);
  late->add_odometry(2.5, kWalk);
  EXPECT_EQ(late->add_estimate(1.4, {0.8, 0.1, 0.05}, kR), FusionOutcome::Applied);
  EXPECT_POSE_NEAR(late->pose(), in_order->pose(), 1e-9, 1e-9);
  EXPECT_TRUE(late->covariance().isApprox(in_order->covariance(), 1e-9));
}

TEST_P(FusionGap, ARebasedTimelineGrowsTheCovarianceForTheDroppedOdometry) {
  FusionHistoryConfig config;
  config.rebase_after = 100;
  auto fusion = make(config);
  fusion->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  walk(*fusion, 0.0, 6.0);
  const Eigen::Matrix3d covariance_before = fusion->covariance();
  // The source's clock steps back by 5 s: 1 s of samples cannot be placed, then the new timeline
  // is taken; the robot walked 0.5 m meanwhile.
  int k = 0;
  for (; k < 100; ++k) ASSERT_EQ(fusion->add_odometry(1.0 + 0.01 * k, kWalk), FusionOutcome::Backwards);
  ASSERT_EQ(fusion->add_odometry(1.0 + 0.01 * k, kWalk), FusionOutcome::Predicted);
  const double variance = std::pow(config.gap_max_speed * (1.0 + config.odometry_timeout), 2);
  EXPECT_GT(fusion->covariance()(0, 0), covariance_before(0, 0) + 0.7 * variance);
  EXPECT_EQ(fusion->add_estimate(2.0, {3.5, 0.0, 0.0}, kR), FusionOutcome::Applied);
}

TEST(FusionGapConfig, TheShippedFileStatesTheDefaultsAndTheFilterGetsThem) {
  const LocalizerConfig shipped =
      load_localizer_config(std::string(ILM_SOURCE_DIR) + "/config/localizer/ilm.yaml");
  const FusionHistoryConfig defaults;
  EXPECT_EQ(shipped.fusion.odometry_timeout, defaults.odometry_timeout);
  EXPECT_EQ(shipped.fusion.max_speed, defaults.gap_max_speed);
  EXPECT_EQ(shipped.fusion.max_turn_rate, defaults.gap_max_turn_rate);
  const TempDir dir;
  const LocalizerConfig c = load_localizer_config(
      dir.write("fusion.yaml", "fusion:\n  odometry_timeout: 0.5\n  max_speed: 1.0\n  max_turn_rate: 0\n"));
  const PoseFusionConfig fusion = pose_fusion_config(c, FusionHistoryConfig{});
  EXPECT_EQ(fusion.history.odometry_timeout, 0.5);
  EXPECT_EQ(fusion.history.gap_max_speed, 1.0);
  EXPECT_EQ(fusion.history.gap_max_turn_rate, 0.0);
}

TEST(FusionGapConfig, BadValuesNameTheKey) {
  const TempDir dir;
  for (const char* bad : {"fusion:\n  odometry_timeout: 0\n", "fusion:\n  max_speed: -1\n",
                          "fusion:\n  max_turn_rate: .nan\n", "fusion:\n  max_speed: fast\n"}) {
    try {
      load_localizer_config(dir.write("bad.yaml", bad));
      ADD_FAILURE() << "accepted " << bad;
    } catch (const ConfigError& e) {
      const std::string text = bad;
      const std::string key = "fusion." + text.substr(10, text.find(':', 10) - 10);
      EXPECT_EQ(e.key(), key) << bad;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BothFilters, FusionGap, ::testing::Values(FusionFilter::Ekf, FusionFilter::Particle),
                         [](const ::testing::TestParamInfo<FusionFilter>& param_info) {
                           return std::string(to_string(param_info.param));
                         });

}  // namespace
}  // namespace ilm
