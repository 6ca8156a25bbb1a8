// The PoseFusion contract (paper, "Filtering", with measurement delay), one suite stamped out for
// both fusion filters the fusion service can run, EkfFusion and ParticleFusion: a late estimate is
// placed at its stamp and gives what the filter fed every event in stamp order gives; estimates
// older than the window, odometry running backwards or jumping ahead, and malformed input are
// dropped without touching the state; implausible estimates are gated and repeated ones reset the
// filter; reset and restore place the state; time without odometry grows the covariance so that
// the next correct fix passes the gate; and steady-state updates allocate nothing. The filters'
// own cases (the EKF against a plain PoseEkf, the particle filter's seed, resampling and config):
// test_ekf_fusion.cpp, test_particle_fusion.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "allocation_counter.hpp"
#include "fusion_test_helpers.hpp"
#include "ilm/core/fusion/ekf_fusion.hpp"
#include "ilm/core/fusion/particle_fusion.hpp"

namespace ilm {
namespace {

using test::curving_walk;
using test::deliver_late;
using test::WalkEvent;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Eigen::Matrix3d kR = Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal();
const Odometry kWalk{0.5, 0.0, 0.0};  ///< [m/s] straight along the body x axis

/// What differs between the filters: how each is built, and how exact it is.
template <typename Fusion>
struct FilterTraits;

template <>
struct FilterTraits<EkfFusion> {
  /// [m, rad] two runs that should give the same state differ by rounding only (a replay predicts
  /// over other intervals than the stamp-order run does).
  static constexpr double kReplayTolerance = 1e-9;
  static constexpr double kCovarianceReplayTolerance = 1e-12;
  /// [m, rad] how far the state's mean may be from the exact answer: the EKF is exact.
  static constexpr double kMeanTolerance = 1e-9;
  static std::unique_ptr<EkfFusion> make(const FusionHistoryConfig& history = {},
                                         int reset_after_rejections = EkfConfig{}.reset_after_rejections) {
    EkfConfig ekf;
    ekf.reset_after_rejections = reset_after_rejections;
    return std::make_unique<EkfFusion>(ekf, history);
  }
};

template <>
struct FilterTraits<ParticleFusion> {
  /// The random stream is part of the replayed state: a replay gives bitwise the same particles.
  static constexpr double kReplayTolerance = 0.0;
  static constexpr double kCovarianceReplayTolerance = 0.0;
  /// [m, rad] the Monte Carlo error of 200 particles.
  static constexpr double kMeanTolerance = 0.05;
  static std::unique_ptr<ParticleFusion> make(
      const FusionHistoryConfig& history = {},
      int reset_after_rejections = ParticleFusionConfig{}.reset_after_rejections) {
    ParticleFusionConfig config;
    config.reset_after_rejections = reset_after_rejections;
    return std::make_unique<ParticleFusion>(config, history);
  }
};

/// For tests that integrate sparse odometry samples (0.5-1 s apart): every velocity holds until
/// the next sample (the FusionGap cases below test the odometry timeout).
FusionHistoryConfig sparse_odometry() {
  FusionHistoryConfig config;
  config.odometry_timeout = 1e9;
  return config;
}

template <typename Fusion>
class PoseFusionContract : public ::testing::Test {
 protected:
  using Traits = FilterTraits<Fusion>;
  static constexpr double kMean = Traits::kMeanTolerance;

  static std::unique_ptr<Fusion> make(const FusionHistoryConfig& history = {}) {
    return Traits::make(history);
  }

  /// The two filters hold the same state, up to the filter's replay tolerance.
  static void expect_same_state(const Fusion& actual, const Fusion& expected) {
    EXPECT_POSE_NEAR(actual.pose(), expected.pose(), Traits::kReplayTolerance, Traits::kReplayTolerance);
    EXPECT_LE((actual.covariance() - expected.covariance()).cwiseAbs().maxCoeff(),
              Traits::kCovarianceReplayTolerance);
  }

  /// Walks along x at kWalk from t0 for `seconds`: odometry at 100 Hz, an exact fix every 0.1 s.
  static void walk(Fusion& fusion, double t0, double seconds) {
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

using FusionFilters = ::testing::Types<EkfFusion, ParticleFusion>;

class FilterNames {
 public:
  template <typename T>
  static std::string GetName(int) {
    if (std::is_same_v<T, EkfFusion>) return "EkfFusion";
    if (std::is_same_v<T, ParticleFusion>) return "ParticleFusion";
    return "Unknown";
  }
};

TYPED_TEST_SUITE(PoseFusionContract, FusionFilters, FilterNames);

// Delayed estimates ----------------------------------------------------------------------------

TYPED_TEST(PoseFusionContract, LateEstimatesGiveTheStampOrderResult) {
  const auto events = curving_walk(3.0, 0.05, 0.1);
  auto in_order = this->make(), late = this->make();
  EXPECT_EQ(deliver_late(*in_order, events, 0.0, kR), 0);
  EXPECT_EQ(deliver_late(*late, events, 0.3, kR), 0);
  ASSERT_TRUE(late->initialized());
  EXPECT_GT(late->last_replayed(), 1u) << "the last estimate should have been replayed";
  this->expect_same_state(*late, *in_order);
}

TYPED_TEST(PoseFusionContract, EstimatesArrivingOutOfOrderGiveTheStampOrderResult) {
  const auto events = curving_walk(3.0, 0.05, 0.1);
  // Only the last 2 s are kept: the estimates of that window, fed newest first after all the
  // odometry, against the same estimates fed in stamp order.
  std::vector<WalkEvent> fed, estimates;
  for (const WalkEvent& e : events)
    if (!e.is_estimate || e.t >= 1.05) fed.push_back(e);
  auto in_order = this->make(), reversed = this->make();
  deliver_late(*in_order, fed, 0.0, kR);
  for (const WalkEvent& e : fed)
    if (e.is_estimate)
      estimates.push_back(e);
    else
      reversed->add_odometry(e.t, e.u);
  std::reverse(estimates.begin(), estimates.end());
  for (const WalkEvent& e : estimates) reversed->add_estimate(e.t, e.z, kR);
  this->expect_same_state(*reversed, *in_order);
}

TYPED_TEST(PoseFusionContract, ALateEstimateIsPlacedAtItsStampNotAppliedNow) {
  // Applying a 0.3 s old pose at the current time would pull the state back along the walk: the
  // robot walked 1 m, and an estimate of 0.705 s saying x = 0.705 agrees; applied now it would pull
  // the mean back by more than half of the 0.3 m.
  auto fusion = this->make();
  ASSERT_EQ(fusion->add_estimate(0.0, {0.0, 0.0, 0.0}, kR), FusionOutcome::Reset);
  for (int k = 0; k <= 100; ++k) fusion->add_odometry(0.01 * k, {1.0, 0.0, 0.0});
  ASSERT_EQ(fusion->add_estimate(0.705, {0.705, 0.0, 0.0}, kR), FusionOutcome::Applied);
  EXPECT_NEAR(fusion->pose().x, 1.0, std::max(this->kMean, 1e-6));
  EXPECT_NEAR(fusion->pose().y, 0.0, this->kMean);
  EXPECT_NEAR(fusion->time(), 1.0, 1e-12);
  EXPECT_EQ(fusion->last_replayed(), 31u);  // the estimate and the 30 odometry samples after it
}

TYPED_TEST(PoseFusionContract, FirstLateEstimateInitializesAtItsStampAndReplays) {
  auto fusion = this->make();
  for (int k = 0; k <= 100; ++k) fusion->add_odometry(0.01 * k, {1.0, 0.0, 0.0});
  EXPECT_FALSE(fusion->initialized());
  EXPECT_EQ(fusion->add_estimate(0.6, {2.0, 1.0, 0.0}, kR), FusionOutcome::Reset);
  ASSERT_TRUE(fusion->initialized());
  EXPECT_POSE_NEAR(fusion->pose(), (Pose2{2.4, 1.0, 0.0}), this->kMean, this->kMean);
}

TYPED_TEST(PoseFusionContract, EstimatesOlderThanTheWindowAreTooOld) {
  FusionHistoryConfig config;
  config.buffer_seconds = 1.0;
  auto fusion = this->make(config);
  fusion->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  for (int k = 0; k <= 300; ++k) fusion->add_odometry(0.01 * k, {0.5, 0.0, 0.0});
  const Pose2 before = fusion->pose();
  const Eigen::Matrix3d cov_before = fusion->covariance();
  EXPECT_EQ(fusion->add_estimate(1.5, {0.75, 0.2, 0.0}, kR), FusionOutcome::TooOld);
  EXPECT_POSE_NEAR(fusion->pose(), before, 0.0, 0.0);
  EXPECT_EQ(fusion->covariance(), cov_before);
  // Inside the window it is placed and applied.
  EXPECT_EQ(fusion->add_estimate(2.5, {1.25, 0.2, 0.0}, kR), FusionOutcome::Applied);
  EXPECT_GT(fusion->pose().y, 0.05);
  // The history holds about buffer_seconds of odometry, not everything since the start.
  EXPECT_LE(fusion->buffered(), 110u);
}

// Odometry checks ------------------------------------------------------------------------------

TYPED_TEST(PoseFusionContract, OdometryGoingBackwardsIsDropped) {
  auto fusion = this->make(sparse_odometry());
  fusion->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  ASSERT_EQ(fusion->add_odometry(0.0, {1.0, 0.0, 0.0}), FusionOutcome::Predicted);
  ASSERT_EQ(fusion->add_odometry(1.0, {1.0, 0.0, 0.0}), FusionOutcome::Predicted);
  const Pose2 before = fusion->pose();
  EXPECT_EQ(fusion->add_odometry(0.5, {-1.0, 0.0, 0.0}), FusionOutcome::Backwards);
  EXPECT_POSE_NEAR(fusion->pose(), before, 0.0, 0.0);
  EXPECT_NEAR(fusion->time(), 1.0, 1e-12);
  EXPECT_EQ(fusion->add_odometry(5000.0, {1.0, 0.0, 0.0}), FusionOutcome::Jumped);
  // The zero-order hold keeps the velocity of the sample at 1.0 s, not the dropped ones.
  ASSERT_EQ(fusion->add_odometry(1.5, {1.0, 0.0, 0.0}), FusionOutcome::Predicted);
  EXPECT_NEAR(fusion->pose().x, 1.5, std::max(2.0 * this->kMean, 1e-9));
}

TYPED_TEST(PoseFusionContract, ABogusOdometryStampIsDroppedAndARealClockJumpIsTakenAfterAWhile) {
  FusionHistoryConfig config = sparse_odometry();
  config.rebase_after = 50;
  // No growth for the motion unseen while the samples were dropped (ARebasedTimeline... tests it):
  // a particle cloud spread over every heading would not move on average.
  config.gap_max_speed = 0.0;
  config.gap_max_turn_rate = 0.0;
  auto fusion = this->make(config);
  fusion->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  for (int k = 0; k <= 100; ++k) fusion->add_odometry(0.01 * k, {1.0, 0.0, 0.0});
  // One stamp 5000 s ahead would otherwise integrate 5 km of walking.
  EXPECT_EQ(fusion->add_odometry(5000.0, {1.0, 0.0, 0.0}), FusionOutcome::Jumped);
  EXPECT_EQ(fusion->add_odometry(1.01, {1.0, 0.0, 0.0}), FusionOutcome::Predicted);
  EXPECT_NEAR(fusion->pose().x, 1.01, this->kMean);
  // The source's clock really restarts at 0: dropped as backwards until the new timeline is taken,
  // and the pose continues from where it was.
  int k = 0;
  for (; k < 50; ++k) EXPECT_EQ(fusion->add_odometry(0.01 * k, {1.0, 0.0, 0.0}), FusionOutcome::Backwards);
  EXPECT_EQ(fusion->add_odometry(0.01 * k, {1.0, 0.0, 0.0}), FusionOutcome::Predicted);
  fusion->add_odometry(0.01 * k + 0.5, {1.0, 0.0, 0.0});
  EXPECT_NEAR(fusion->pose().x, 1.51, this->kMean) << "the pose does not continue after the clock jump";
  // An estimate with a stamp far after all odometry is refused instead of moving the window.
  EXPECT_EQ(fusion->add_estimate(1e6, {0.0, 0.0, 0.0}, kR), FusionOutcome::Invalid);
}

TYPED_TEST(PoseFusionContract, MalformedInputIsRefusedAndLeavesTheStateAlone) {
  auto fusion = this->make(), twin = this->make();
  for (auto* f : {fusion.get(), twin.get()}) {
    f->add_estimate(0.0, {1.0, 2.0, 0.5}, kR);
    f->add_odometry(0.0, {0.3, 0.0, 0.0});
  }
  const Pose2 before = fusion->pose();
  EXPECT_EQ(fusion->add_odometry(0.1, {kNaN, 0.0, 0.0}), FusionOutcome::Invalid);
  EXPECT_EQ(fusion->add_odometry(kNaN, {0.0, 0.0, 0.0}), FusionOutcome::Invalid);
  EXPECT_EQ(fusion->add_odometry(0.1, {11.0, 0.0, 0.0}), FusionOutcome::Invalid);
  EXPECT_EQ(fusion->add_odometry(0.1, {0.0, -11.0, 0.0}), FusionOutcome::Invalid);
  EXPECT_EQ(fusion->add_odometry(0.1, {0.0, 0.0, 25.0}), FusionOutcome::Invalid);
  EXPECT_EQ(fusion->add_estimate(0.0, {kNaN, 2.0, 0.5}, kR), FusionOutcome::Invalid);
  EXPECT_EQ(fusion->add_estimate(kNaN, {1.0, 2.0, 0.5}, kR), FusionOutcome::Invalid);
  Eigen::Matrix3d nan_r = kR;
  nan_r(1, 1) = kNaN;
  EXPECT_EQ(fusion->add_estimate(0.0, {1.0, 2.0, 0.5}, nan_r), FusionOutcome::Invalid);
  Eigen::Matrix3d indefinite = kR;
  indefinite(2, 2) = -0.01;
  EXPECT_EQ(fusion->add_estimate(0.0, {1.0, 2.0, 0.5}, indefinite), FusionOutcome::Invalid);
  EXPECT_EQ(fusion->add_estimate(0.0, {1.0, 2.0, 0.5}, Eigen::Matrix3d::Zero()), FusionOutcome::Invalid);
  Eigen::Matrix3d asymmetric = kR;
  asymmetric(0, 1) = 0.01;
  EXPECT_EQ(fusion->add_estimate(0.0, {1.0, 2.0, 0.5}, asymmetric), FusionOutcome::Invalid);
  EXPECT_EQ(fusion->restore(0.0, {1.0, kNaN, 0.5}, kR), FusionOutcome::Invalid);
  EXPECT_EQ(fusion->add_estimate(100.0, {1.0, 2.0, 0.5}, kR), FusionOutcome::Invalid) << "stamp far ahead";
  EXPECT_POSE_NEAR(fusion->pose(), before, 0.0, 0.0);
  EXPECT_EQ(fusion->buffered(), 2u);
  // The next steps stay identical to those of a twin that never saw the malformed input.
  for (auto* f : {fusion.get(), twin.get()}) f->add_odometry(0.5, {0.3, 0.0, 0.0});
  EXPECT_POSE_NEAR(fusion->pose(), twin->pose(), 0.0, 0.0);
  EXPECT_EQ(fusion->covariance(), twin->covariance());
}

// The gate ---------------------------------------------------------------------------------------

TYPED_TEST(PoseFusionContract, GatesAFarEstimateAndResetsAfterRepeatedRejections) {
  auto fusion = FilterTraits<TypeParam>::make({}, 3);
  fusion->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  for (int k = 0; k <= 100; ++k) fusion->add_odometry(0.01 * k, {0.0, 0.0, 0.0});
  const Pose2 before = fusion->pose();
  // Every estimate below is late, so each one rolls the filter back: the counter is replayed state.
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(fusion->add_estimate(0.5 + 0.1 * i, {10.0, 0.0, 0.0}, kR), FusionOutcome::Gated);
    EXPECT_POSE_NEAR(fusion->pose(), before, 1e-12, 1e-12);
  }
  EXPECT_EQ(fusion->add_estimate(0.9, {10.0, 0.0, 0.0}, kR), FusionOutcome::Reset);
  EXPECT_NEAR(fusion->pose().x, 10.0, this->kMean);
  // A plausible estimate after the reset is applied again.
  EXPECT_EQ(fusion->add_estimate(1.0, {10.05, 0.0, 0.0}, kR), FusionOutcome::Applied);
}

TYPED_TEST(PoseFusionContract, OneOutlierTenMetresOffIsGatedAndChangesNothing) {
  auto fusion = this->make();
  deliver_late(*fusion, curving_walk(2.0, 0.05, 0.1), 0.0, kR);
  const Pose2 before = fusion->pose();
  const Eigen::Matrix3d cov_before = fusion->covariance();
  const Pose2 far{before.x + 10.0, before.y, before.theta};
  EXPECT_EQ(fusion->add_estimate(fusion->time(), far, kR), FusionOutcome::Gated);
  EXPECT_POSE_NEAR(fusion->pose(), before, 0.0, 0.0);
  EXPECT_EQ(fusion->covariance(), cov_before);
}

// Reset and restore ------------------------------------------------------------------------------

TYPED_TEST(PoseFusionContract, ResetPlacesTheStateAndForgetsTheHistory) {
  auto fusion = this->make(sparse_odometry());
  for (int k = 0; k <= 50; ++k) fusion->add_odometry(0.01 * k, {1.0, 0.0, 0.0});
  fusion->reset({3.0, -1.0, M_PI / 2.0}, kR, 10.0);
  EXPECT_TRUE(fusion->initialized());
  EXPECT_EQ(fusion->buffered(), 0u);
  EXPECT_EQ(fusion->add_estimate(9.0, {3.0, -1.0, M_PI / 2.0}, kR), FusionOutcome::TooOld);
  fusion->add_odometry(10.0, {1.0, 0.0, 0.0});
  fusion->add_odometry(10.5, {1.0, 0.0, 0.0});
  // (The particle filter's heading is the circular mean of a linearly centred spread.)
  EXPECT_POSE_NEAR(fusion->pose(), (Pose2{3.0, -0.5, M_PI / 2.0}), 2.0 * this->kMean, 2.0 * this->kMean);
}

TYPED_TEST(PoseFusionContract, RestoredStateIsPlacedAtItsStampAndOdometryReplayedFromIt) {
  auto fusion = this->make();
  for (int k = 0; k <= 100; ++k) fusion->add_odometry(0.01 * k, {1.0, 0.0, 0.0});
  ASSERT_FALSE(fusion->initialized());
  // A previous instance's state of 0.5 s, 12 m from anything seen: taken as it is, not gated.
  EXPECT_EQ(fusion->restore(0.5, {12.0, 0.0, 0.0}, kR), FusionOutcome::Reset);
  EXPECT_POSE_NEAR(fusion->pose(), (Pose2{12.5, 0.0, 0.0}), this->kMean, this->kMean);
  EXPECT_EQ(fusion->restore(0.5, {kNaN, 0.0, 0.0}, kR), FusionOutcome::Invalid);
}

TYPED_TEST(PoseFusionContract, TheGapBeforeTheFirstOdometryIsBridgedWithItsVelocity) {
  // A restored state of 0.5 s, and this process's odometry starting only at 0.8 s.
  auto fusion = this->make();
  ASSERT_EQ(fusion->restore(0.5, {12.0, 0.0, 0.0}, kR), FusionOutcome::Reset);
  for (int k = 80; k <= 100; ++k) fusion->add_odometry(0.01 * k, {1.0, 0.0, 0.0});
  EXPECT_POSE_NEAR(fusion->pose(), (Pose2{12.5, 0.0, 0.0}), this->kMean, this->kMean);
}

// Time without odometry (a stalled walking engine or state estimator): the velocity holds for the
// odometry timeout; beyond it the pose stays where it is and the covariance grows by the robot's
// maximum speed and turn rate, so that the solver's next correct fix is fused, not gated out.

TYPED_TEST(PoseFusionContract, TwoSecondsWithoutOdometryGrowTheCovarianceAndTheNextFixPassesTheGate) {
  const FusionHistoryConfig config;  // timeout 0.25 s, 2 m/s, 6 rad/s
  auto fusion = this->make(config);
  fusion->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  this->walk(*fusion, 0.0, 2.0);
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
  this->walk(*fusion, 4.01, 0.5);
  EXPECT_NEAR(fusion->pose().x, 2.25, 0.1);
  EXPECT_NEAR(fusion->pose().y, 0.0, 0.1);
  EXPECT_NEAR(fusion->pose().theta, 0.0, 0.05);
}

TYPED_TEST(PoseFusionContract, WithoutTheGrowthTheRightFixIsGatedOut) {
  // With no growth, a 3 s gap leaves the state as sure of itself as before, 1.4 m behind: the
  // solver's right fix is refused as implausible (what the stalled pipeline did).
  FusionHistoryConfig config;
  config.gap_max_speed = 0.0;
  config.gap_max_turn_rate = 0.0;
  auto fusion = this->make(config);
  fusion->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  this->walk(*fusion, 0.0, 2.0);
  ASSERT_EQ(fusion->add_odometry(5.0, kWalk), FusionOutcome::Predicted);
  EXPECT_EQ(fusion->add_estimate(5.0, {2.5, 0.0, 0.0}, kR), FusionOutcome::Gated);
  // With it, the same fix is taken.
  auto growing = this->make();
  growing->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  this->walk(*growing, 0.0, 2.0);
  ASSERT_EQ(growing->add_odometry(5.0, kWalk), FusionOutcome::Predicted);
  EXPECT_EQ(growing->add_estimate(5.0, {2.5, 0.0, 0.0}, kR), FusionOutcome::Applied);
}

TYPED_TEST(PoseFusionContract, AGapWithinTheTimeoutIsBridgedWithTheHeldVelocityAlone) {
  auto fusion = this->make();
  fusion->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  this->walk(*fusion, 0.0, 1.0);
  const Eigen::Matrix3d covariance_before = fusion->covariance();
  // 0.2 s without a sample (lost best-effort samples): the held velocity is integrated.
  ASSERT_EQ(fusion->add_odometry(1.2, kWalk), FusionOutcome::Predicted);
  EXPECT_NEAR(fusion->pose().x, 0.6, 0.05);
  // Process noise only: 0.015 m^2/s for 0.2 s.
  EXPECT_LT(fusion->covariance()(0, 0), covariance_before(0, 0) + 0.01);
}

TYPED_TEST(PoseFusionContract, FixesDuringTheGapCorrectAndTheGrowthGoesOnFromThem) {
  // The camera goes on while the odometry stalls: each fix is fused; between two of them the
  // covariance grows by the motion possible in 0.1 s.
  auto fusion = this->make();
  fusion->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  this->walk(*fusion, 0.0, 1.0);
  for (int k = 1; k <= 10; ++k) {
    const double t = 1.0 + 0.1 * k;
    const FusionOutcome o = fusion->add_estimate(t, {kWalk.v_forward * t, 0.0, 0.0}, kR);
    EXPECT_TRUE(o == FusionOutcome::Applied) << "t = " << t;
  }
  EXPECT_NEAR(fusion->pose().x, 1.0, 0.1);
  EXPECT_DOUBLE_EQ(fusion->time(), 2.0);
  ASSERT_EQ(fusion->add_odometry(2.01, kWalk), FusionOutcome::Predicted);
}

TYPED_TEST(PoseFusionContract, AFixDeliveredLateIntoTheGapGivesTheStampOrderResult) {
  // The growth is part of the replayed step: an estimate placed into the gap after the odometry
  // that ended it gives the same state as one that arrived first.
  auto in_order = this->make(), late = this->make();
  for (auto* f : {in_order.get(), late.get()}) {
    f->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
    this->walk(*f, 0.0, 1.0);
  }
  // (An estimate more than max_estimate_lead after every event is refused: 1.4 s, not later.)
  ASSERT_EQ(in_order->add_estimate(1.4, {0.8, 0.1, 0.05}, kR), FusionOutcome::Applied);
  in_order->add_odometry(2.5, kWalk);
  late->add_odometry(2.5, kWalk);
  EXPECT_EQ(late->add_estimate(1.4, {0.8, 0.1, 0.05}, kR), FusionOutcome::Applied);
  EXPECT_POSE_NEAR(late->pose(), in_order->pose(), 1e-9, 1e-9);
  EXPECT_TRUE(late->covariance().isApprox(in_order->covariance(), 1e-9));
}

TYPED_TEST(PoseFusionContract, ARebasedTimelineGrowsTheCovarianceForTheDroppedOdometry) {
  FusionHistoryConfig config;
  config.rebase_after = 100;
  auto fusion = this->make(config);
  fusion->add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  this->walk(*fusion, 0.0, 6.0);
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

// No allocation ----------------------------------------------------------------------------------

TYPED_TEST(PoseFusionContract, SteadyStateAllocatesNothing) {
  auto fusion = this->make();
  deliver_late(*fusion, curving_walk(3.0, 0.05, 0.1), 0.0, kR);  // warm up; the 2 s window is full
  const long before = test::allocation_count.load();
  for (int k = 301; k < 1000; ++k) {
    fusion->add_odometry(0.01 * k, {0.5, 0.0, 0.1});
    if (k % 10 == 0) fusion->add_estimate(0.01 * k - 0.1, fusion->pose(), kR);
    if (k % 97 == 0) fusion->add_estimate(0.01 * k, {fusion->pose().x + 10.0, 0.0, 0.0}, kR);  // gated
  }
  fusion->reset(fusion->pose(), kR, 10.0);
  fusion->add_odometry(10.01, {0.5, 0.0, 0.1});
  EXPECT_EQ(test::allocation_count.load() - before, 0);
}

}  // namespace
}  // namespace ilm
