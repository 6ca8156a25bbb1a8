// EkfFusion (paper, "Filtering", with measurement delay): a late estimate replayed through the
// buffered odometry gives what a filter fed every event in stamp order gives (the oracle below),
// estimates older than the buffer and odometry running backwards are dropped without touching the
// state, malformed input is refused, and steady-state updates allocate nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <vector>

#include "allocation_counter.hpp"
#include "ilm/core/ekf_fusion.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// For tests that integrate sparse odometry samples (0.5-1 s apart): every velocity holds until
/// the next sample (test_fusion_gap.cpp tests the odometry timeout).
FusionHistoryConfig sparse_odometry() {
  FusionHistoryConfig config;
  config.odometry_timeout = 1e9;
  return config;
}

struct Event {
  double t;
  bool is_estimate;
  Odometry u;
  Pose2 z;
};

const Eigen::Matrix3d kR = Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal();

/// The oracle: a plain PoseEkf fed the events in stamp order (zero-order hold odometry; an
/// estimate after odometry of the same stamp).
Pose2 stamp_order_filter(std::vector<Event> events, Eigen::Matrix3d* covariance) {
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
  PoseEkf ekf;
  Odometry u;
  bool have_u = false;
  double t_prev = 0.0;
  for (const Event& e : events) {
    if (have_u) ekf.predict(u, e.t - t_prev);
    t_prev = e.t;
    if (e.is_estimate) {
      ekf.correct(e.z, kR);
    } else {
      u = e.u;
      have_u = true;
    }
  }
  *covariance = ekf.covariance();
  return ekf.pose();
}

/// 3 s of a curving walk: odometry at 100 Hz, and estimates of the true pose (with noise) every
/// 0.1 s, the first at 0.25 s.
std::vector<Event> curving_walk() {
  std::mt19937 rng = test::make_rng();
  std::vector<Event> events;
  Pose2 truth{1.0, -2.0, 0.3};
  const Odometry u{0.5, 0.05, 0.4};
  for (int k = 0; k <= 300; ++k) {
    const double t = 0.01 * k;
    events.push_back({t, false, {u.v_forward + test::uniform(rng, -0.05, 0.05), u.v_side, u.yaw_rate}, {}});
    if (k % 10 == 5 && k > 20) {
      const Pose2 z{truth.x + test::uniform(rng, -0.1, 0.1), truth.y + test::uniform(rng, -0.1, 0.1),
                    truth.theta + test::uniform(rng, -0.05, 0.05)};
      events.push_back({t, true, {}, z});
    }
    truth = truth.compose({u.v_forward * 0.01, u.v_side * 0.01, u.yaw_rate * 0.01});
  }
  return events;
}

/// Delivers the events with every estimate `delay` seconds late (after the odometry up to its
/// stamp + delay), then the remaining estimates at the end.
void deliver_late(EkfFusion& fusion, const std::vector<Event>& events, double delay) {
  std::vector<Event> pending;
  for (const Event& e : events) {
    if (e.is_estimate) {
      pending.push_back(e);
      continue;
    }
    ASSERT_EQ(fusion.add_odometry(e.t, e.u), FusionOutcome::Predicted) << "t = " << e.t;
    for (auto it = pending.begin(); it != pending.end();) {
      if (it->t + delay > e.t + 1e-9) {
        ++it;
        continue;
      }
      const FusionOutcome outcome = fusion.add_estimate(it->t, it->z, kR);
      EXPECT_TRUE(outcome == FusionOutcome::Applied || outcome == FusionOutcome::Reset) << "t = " << it->t;
      it = pending.erase(it);
    }
  }
  for (const Event& e : pending) fusion.add_estimate(e.t, e.z, kR);
}

TEST(EkfFusion, LateEstimatesGiveTheStampOrderResult) {
  const auto events = curving_walk();
  Eigen::Matrix3d expected_cov;
  const Pose2 expected = stamp_order_filter(events, &expected_cov);
  EkfFusion fusion;
  deliver_late(fusion, events, 0.3);
  ASSERT_TRUE(fusion.initialized());
  EXPECT_POSE_NEAR(fusion.pose(), expected, 1e-9, 1e-9);
  EXPECT_LT((fusion.covariance() - expected_cov).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(fusion.last_replayed(), 1u) << "the last estimate should have been replayed";
}

TEST(EkfFusion, ReplayDiffersFromApplyingTheEstimateNow) {
  // The point of the replay: applying a 0.3 s old pose at the current time would pull the state
  // back along the walk. Here the estimate is exact, so the replayed pose stays near the truth.
  EkfFusion fusion;
  const Odometry walk{1.0, 0.0, 0.0};
  ASSERT_EQ(fusion.add_estimate(0.0, {0.0, 0.0, 0.0}, kR), FusionOutcome::Reset);
  for (int k = 0; k <= 100; ++k) fusion.add_odometry(0.01 * k, walk);
  // Truth at 0.705 s is x = 0.705; the filter (no drift here) says the same, at 1.0 s x = 1.0.
  ASSERT_EQ(fusion.add_estimate(0.705, {0.705, 0.0, 0.0}, kR), FusionOutcome::Applied);
  EXPECT_POSE_NEAR(fusion.pose(), (Pose2{1.0, 0.0, 0.0}), 1e-6, 1e-9);
  EXPECT_NEAR(fusion.time(), 1.0, 1e-12);
  EXPECT_EQ(fusion.last_replayed(), 31u);  // the estimate and the 30 odometry samples after it
}

TEST(EkfFusion, EstimatesArrivingOutOfOrderGiveTheStampOrderResult) {
  const auto events = curving_walk();
  EkfFusion fusion;
  std::vector<Event> estimates;
  for (const Event& e : events)
    if (e.is_estimate)
      estimates.push_back(e);
    else
      fusion.add_odometry(e.t, e.u);
  // Only the last 2 s are buffered: feed the estimates of that window newest first.
  std::reverse(estimates.begin(), estimates.end());
  std::vector<Event> fed(events.begin(), events.end());
  fed.erase(
      std::remove_if(fed.begin(), fed.end(), [](const Event& e) { return e.is_estimate && e.t < 1.05; }),
      fed.end());
  for (const Event& e : estimates)
    if (e.t >= 1.05) fusion.add_estimate(e.t, e.z, kR);
  Eigen::Matrix3d expected_cov;
  const Pose2 expected = stamp_order_filter(fed, &expected_cov);
  EXPECT_POSE_NEAR(fusion.pose(), expected, 1e-9, 1e-9);
  EXPECT_LT((fusion.covariance() - expected_cov).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(EkfFusion, EstimatesOlderThanTheBufferAreRejected) {
  FusionHistoryConfig config;
  config.buffer_seconds = 1.0;
  EkfFusion fusion({}, config);
  fusion.add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  for (int k = 0; k <= 300; ++k) fusion.add_odometry(0.01 * k, {0.5, 0.0, 0.0});
  const Pose2 before = fusion.pose();
  const Eigen::Matrix3d cov_before = fusion.covariance();
  EXPECT_EQ(fusion.add_estimate(1.5, {0.75, 0.2, 0.0}, kR), FusionOutcome::TooOld);
  EXPECT_POSE_NEAR(fusion.pose(), before, 0.0, 0.0);
  EXPECT_EQ(fusion.covariance(), cov_before);
  // Inside the window it is placed and applied.
  EXPECT_EQ(fusion.add_estimate(2.5, {1.25, 0.2, 0.0}, kR), FusionOutcome::Applied);
  EXPECT_GT(fusion.pose().y, 0.05);
  // The history holds about buffer_seconds of odometry, not everything since the start.
  EXPECT_LE(fusion.buffered(), 110u);
}

TEST(EkfFusion, OdometryGoingBackwardsIsDropped) {
  EkfFusion fusion({}, sparse_odometry());
  fusion.add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  ASSERT_EQ(fusion.add_odometry(0.0, {1.0, 0.0, 0.0}), FusionOutcome::Predicted);
  ASSERT_EQ(fusion.add_odometry(1.0, {1.0, 0.0, 0.0}), FusionOutcome::Predicted);
  const Pose2 before = fusion.pose();
  EXPECT_EQ(fusion.add_odometry(0.5, {-1.0, 0.0, 0.0}), FusionOutcome::Backwards);
  EXPECT_POSE_NEAR(fusion.pose(), before, 0.0, 0.0);
  EXPECT_NEAR(fusion.time(), 1.0, 1e-12);
  // The zero-order hold keeps the velocity of the sample at 1.0 s, not the dropped one.
  ASSERT_EQ(fusion.add_odometry(1.5, {1.0, 0.0, 0.0}), FusionOutcome::Predicted);
  EXPECT_NEAR(fusion.pose().x, 1.5, 1e-9);
}

TEST(EkfFusion, ABogusOdometryStampIsDroppedAndARealClockJumpIsTakenAfterAWhile) {
  FusionHistoryConfig config = sparse_odometry();
  config.rebase_after = 50;
  EkfFusion fusion({}, config);
  fusion.add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  for (int k = 0; k <= 100; ++k) fusion.add_odometry(0.01 * k, {1.0, 0.0, 0.0});
  // One stamp 5000 s ahead would otherwise integrate 5 km of walking.
  EXPECT_EQ(fusion.add_odometry(5000.0, {1.0, 0.0, 0.0}), FusionOutcome::Jumped);
  EXPECT_EQ(fusion.add_odometry(1.01, {1.0, 0.0, 0.0}), FusionOutcome::Predicted);
  EXPECT_NEAR(fusion.pose().x, 1.01, 1e-9);
  // The source's clock really restarts at 0: dropped as backwards until the new timeline is taken,
  // and the pose continues from where it was.
  int k = 0;
  for (; k < 50; ++k) EXPECT_EQ(fusion.add_odometry(0.01 * k, {1.0, 0.0, 0.0}), FusionOutcome::Backwards);
  EXPECT_EQ(fusion.add_odometry(0.01 * k, {1.0, 0.0, 0.0}), FusionOutcome::Predicted);
  fusion.add_odometry(0.01 * k + 0.5, {1.0, 0.0, 0.0});
  EXPECT_NEAR(fusion.pose().x, 1.51, 1e-9) << "the pose does not continue after the clock jump";
  // An estimate with a stamp far after all odometry is refused instead of moving the window.
  EXPECT_EQ(fusion.add_estimate(1e6, {0.0, 0.0, 0.0}, kR), FusionOutcome::Invalid);
}

TEST(EkfFusion, MalformedInputIsRefusedAndLeavesTheStateAlone) {
  EkfFusion fusion;
  fusion.add_estimate(0.0, {1.0, 2.0, 0.5}, kR);
  fusion.add_odometry(0.0, {0.3, 0.0, 0.0});
  const Pose2 before = fusion.pose();
  EXPECT_EQ(fusion.add_odometry(0.1, {kNaN, 0.0, 0.0}), FusionOutcome::Invalid);
  EXPECT_EQ(fusion.add_odometry(0.1, {11.0, 0.0, 0.0}), FusionOutcome::Invalid);
  EXPECT_EQ(fusion.add_odometry(0.1, {0.0, -11.0, 0.0}), FusionOutcome::Invalid);
  EXPECT_EQ(fusion.add_odometry(0.1, {0.0, 0.0, 25.0}), FusionOutcome::Invalid);
  EXPECT_EQ(fusion.add_odometry(kNaN, {0.0, 0.0, 0.0}), FusionOutcome::Invalid);
  EXPECT_EQ(fusion.add_estimate(0.0, {kNaN, 2.0, 0.5}, kR), FusionOutcome::Invalid);
  Eigen::Matrix3d indefinite = kR;
  indefinite(2, 2) = -0.01;
  EXPECT_EQ(fusion.add_estimate(0.0, {1.0, 2.0, 0.5}, indefinite), FusionOutcome::Invalid);
  EXPECT_EQ(fusion.add_estimate(0.0, {1.0, 2.0, 0.5}, Eigen::Matrix3d::Zero()), FusionOutcome::Invalid);
  Eigen::Matrix3d asymmetric = kR;
  asymmetric(0, 1) = 0.01;
  EXPECT_EQ(fusion.add_estimate(0.0, {1.0, 2.0, 0.5}, asymmetric), FusionOutcome::Invalid);
  EXPECT_POSE_NEAR(fusion.pose(), before, 0.0, 0.0);
  EXPECT_EQ(fusion.buffered(), 2u);
}

TEST(EkfFusion, GatesAFarEstimateAndResetsAfterRepeatedRejections) {
  EkfConfig ekf;
  ekf.reset_after_rejections = 3;
  EkfFusion fusion(ekf);
  fusion.add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  for (int k = 0; k <= 100; ++k) fusion.add_odometry(0.01 * k, {0.0, 0.0, 0.0});
  // The counter survives replays: every estimate below is late, so each one rolls the filter back.
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(fusion.add_estimate(0.5 + 0.1 * i, {10.0, 0.0, 0.0}, kR), FusionOutcome::Gated);
    EXPECT_POSE_NEAR(fusion.pose(), (Pose2{0.0, 0.0, 0.0}), 1e-12, 1e-12);
  }
  EXPECT_EQ(fusion.add_estimate(0.9, {10.0, 0.0, 0.0}, kR), FusionOutcome::Reset);
  EXPECT_NEAR(fusion.pose().x, 10.0, 1e-9);
}

TEST(EkfFusion, FirstLateEstimateInitializesAtItsStampAndReplays) {
  EkfFusion fusion;
  for (int k = 0; k <= 100; ++k) fusion.add_odometry(0.01 * k, {1.0, 0.0, 0.0});
  EXPECT_FALSE(fusion.initialized());
  EXPECT_EQ(fusion.add_estimate(0.6, {2.0, 1.0, 0.0}, kR), FusionOutcome::Reset);
  ASSERT_TRUE(fusion.initialized());
  EXPECT_POSE_NEAR(fusion.pose(), (Pose2{2.4, 1.0, 0.0}), 1e-9, 1e-12);
}

TEST(EkfFusion, ResetRestoresAStateAndForgetsTheHistory) {
  EkfFusion fusion({}, sparse_odometry());
  for (int k = 0; k <= 50; ++k) fusion.add_odometry(0.01 * k, {1.0, 0.0, 0.0});
  fusion.reset({3.0, -1.0, M_PI / 2.0}, kR, 10.0);
  EXPECT_TRUE(fusion.initialized());
  EXPECT_EQ(fusion.buffered(), 0u);
  EXPECT_EQ(fusion.add_estimate(9.0, {3.0, -1.0, M_PI / 2.0}, kR), FusionOutcome::TooOld);
  fusion.add_odometry(10.0, {1.0, 0.0, 0.0});
  fusion.add_odometry(10.5, {1.0, 0.0, 0.0});
  EXPECT_POSE_NEAR(fusion.pose(), (Pose2{3.0, -0.5, M_PI / 2.0}), 1e-9, 1e-12);
}

TEST(EkfFusion, RestoredStateIsPlacedAtItsStampAndOdometryReplayedFromIt) {
  EkfFusion fusion;
  for (int k = 0; k <= 100; ++k) fusion.add_odometry(0.01 * k, {1.0, 0.0, 0.0});
  ASSERT_FALSE(fusion.initialized());
  // A previous instance's state of 0.5 s, 12 m from anything seen: taken as it is, not gated.
  EXPECT_EQ(fusion.restore(0.5, {12.0, 0.0, 0.0}, kR), FusionOutcome::Reset);
  EXPECT_POSE_NEAR(fusion.pose(), (Pose2{12.5, 0.0, 0.0}), 1e-9, 1e-12);
  EXPECT_EQ(fusion.restore(0.5, {kNaN, 0.0, 0.0}, kR), FusionOutcome::Invalid);
}

TEST(EkfFusion, TheGapBeforeTheFirstOdometryIsBridgedWithItsVelocity) {
  // A restored state of 0.5 s, and this process's odometry starting only at 0.8 s.
  EkfFusion fusion;
  ASSERT_EQ(fusion.restore(0.5, {12.0, 0.0, 0.0}, kR), FusionOutcome::Reset);
  for (int k = 80; k <= 100; ++k) fusion.add_odometry(0.01 * k, {1.0, 0.0, 0.0});
  EXPECT_POSE_NEAR(fusion.pose(), (Pose2{12.5, 0.0, 0.0}), 1e-9, 1e-12);
}

TEST(EkfFusion, SteadyStateAllocatesNothing) {
  const auto events = curving_walk();
  EkfFusion fusion;
  deliver_late(fusion, events, 0.0);  // warm up; the buffer is full after 2 s
  const long before = test::allocation_count.load();
  for (int k = 301; k < 1000; ++k) {
    fusion.add_odometry(0.01 * k, {0.5, 0.0, 0.1});
    if (k % 10 == 0) fusion.add_estimate(0.01 * k - 0.3, fusion.pose(), kR);
  }
  EXPECT_EQ(test::allocation_count.load() - before, 0);
}

}  // namespace
}  // namespace ilm
