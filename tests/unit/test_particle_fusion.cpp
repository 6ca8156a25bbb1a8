// ParticleFusion (paper, "Filtering": the particle-filter alternative to the EKF fusion): it tracks
// like EkfFusion on exact data, a late estimate gives exactly the stamp-order result (the random
// stream is part of the replayed state), implausible estimates are gated and repeated ones reset
// the cloud, malformed input changes nothing, a seed repeats a run, the config names a bad field,
// and steady-state updates allocate nothing. Accuracy on simulated trajectories:
// test_particle_fusion_tracking.cpp.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "allocation_counter.hpp"
#include "ilm/core/particle_fusion.hpp"
#include "ilm/core/pose_fusion_factory.hpp"
#include "particle_fusion_helpers.hpp"

namespace ilm {
namespace {

using test::curving_walk;
using test::deliver_late;
using test::FusionEvent;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Eigen::Matrix3d kR = Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal();

/// For tests that integrate sparse odometry samples (0.5-1 s apart): every velocity holds until
/// the next sample (test_fusion_gap.cpp tests the odometry timeout).
FusionHistoryConfig sparse_odometry() {
  FusionHistoryConfig config;
  config.odometry_timeout = 1e9;
  return config;
}

bool same_particles(const ParticleFusion& a, const ParticleFusion& b) {
  for (int i = 0; i < a.particle_count(); ++i) {
    const FusionParticle &p = a.particles()[i], &q = b.particles()[i];
    if (p.pose.x != q.pose.x || p.pose.y != q.pose.y || p.pose.theta != q.pose.theta || p.weight != q.weight)
      return false;
  }
  return true;
}

TEST(ParticleFusion, TracksLikeTheEkfOnExactData) {
  // Exact odometry and exact estimates: both filters follow the truth; the particle filter's
  // Monte Carlo error (a few cm with 200 particles) is all that separates them.
  const auto events = curving_walk(6.0, 0.0, 0.0);
  ParticleFusion pf;
  EkfFusion ekf;
  double max_apart = 0.0, max_heading_apart = 0.0, max_error = 0.0;
  int compared = 0;
  EXPECT_EQ(deliver_late(pf, events, 0.0, kR), 0);
  deliver_late(ekf, events, 0.0, kR);
  // Again, step by step, to compare along the way.
  ParticleFusion pf2;
  EkfFusion ekf2;
  for (const FusionEvent& e : events) {
    if (e.is_estimate) {
      pf2.add_estimate(e.t, e.z, kR);
      ekf2.add_estimate(e.t, e.z, kR);
    } else {
      pf2.add_odometry(e.t, e.u);
      ekf2.add_odometry(e.t, e.u);
    }
    if (!pf2.initialized() || e.t < 1.0) continue;
    ++compared;
    max_apart = std::max(max_apart, position_distance(pf2.pose(), ekf2.pose()));
    max_heading_apart = std::max(max_heading_apart, heading_distance(pf2.pose(), ekf2.pose()));
    max_error = std::max(max_error, position_distance(pf2.pose(), e.truth));
  }
  EXPECT_GT(compared, 400);
  EXPECT_LT(max_apart, 0.03);
  EXPECT_LT(max_heading_apart, 0.02);
  EXPECT_LT(max_error, 0.05);
  EXPECT_POSE_NEAR(pf.pose(), pf2.pose(), 1e-12, 1e-12);
  // The spread agrees with the EKF's covariance to within the sampling error of 200 particles.
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(std::sqrt(pf.covariance()(k, k)), std::sqrt(ekf.covariance()(k, k)),
                0.35 * std::sqrt(ekf.covariance()(k, k)))
        << "axis " << k;
}

TEST(ParticleFusion, LateEstimatesGiveExactlyTheStampOrderResult) {
  // Tolerance 0: the replay after a late estimate repeats the same operations on the same particles
  // with the same random stream that a filter fed in stamp order runs, so the result is bitwise equal.
  const auto events = curving_walk(3.0, 0.05, 0.1);
  ParticleFusion in_order, late;
  EXPECT_EQ(deliver_late(in_order, events, 0.0, kR), 0);
  EXPECT_EQ(deliver_late(late, events, 0.1, kR), 0);
  EXPECT_GT(late.last_replayed(), 1u) << "the last estimate should have been replayed";
  EXPECT_POSE_NEAR(late.pose(), in_order.pose(), 0.0, 0.0);
  EXPECT_EQ(late.covariance(), in_order.covariance());
  EXPECT_TRUE(same_particles(late, in_order));
}

TEST(ParticleFusion, ALateEstimateIsPlacedAtItsStampNotAppliedNow) {
  ParticleFusion pf;
  ASSERT_EQ(pf.add_estimate(0.0, {0.0, 0.0, 0.0}, kR), FusionOutcome::Reset);
  for (int k = 0; k <= 100; ++k) pf.add_odometry(0.01 * k, {1.0, 0.0, 0.0});
  // The robot walked 1 m; an estimate of 0.705 s saying x = 0.705 agrees. Applied now it would pull
  // the mean back by more than half of the 0.3 m (gain 0.055 / 0.095), to about 0.83 m.
  ASSERT_EQ(pf.add_estimate(0.705, {0.705, 0.0, 0.0}, kR), FusionOutcome::Applied);
  EXPECT_NEAR(pf.pose().x, 1.0, 0.05);
  EXPECT_NEAR(pf.time(), 1.0, 1e-12);
  EXPECT_EQ(pf.last_replayed(), 31u);  // the estimate and the 30 odometry samples after it
}

TEST(ParticleFusion, GatesAFarEstimateAndResetsAfterRepeatedRejections) {
  ParticleFusionConfig config;
  config.reset_after_rejections = 3;
  ParticleFusion pf(config);
  pf.add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  for (int k = 0; k <= 100; ++k) pf.add_odometry(0.01 * k, {0.0, 0.0, 0.0});
  const Pose2 before = pf.pose();
  // Every estimate below is late, so each one rolls the filter back: the counter is replayed state.
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(pf.add_estimate(0.5 + 0.1 * i, {10.0, 0.0, 0.0}, kR), FusionOutcome::Gated);
    EXPECT_POSE_NEAR(pf.pose(), before, 1e-12, 1e-12);
  }
  EXPECT_EQ(pf.add_estimate(0.9, {10.0, 0.0, 0.0}, kR), FusionOutcome::Reset);
  EXPECT_NEAR(pf.pose().x, 10.0, 0.05);
  // A plausible estimate after the reset is applied again.
  EXPECT_EQ(pf.add_estimate(1.0, {10.05, 0.0, 0.0}, kR), FusionOutcome::Applied);
}

TEST(ParticleFusion, OneOutlierTenMetresOffIsGatedAndChangesNothing) {
  ParticleFusion pf;
  const auto events = curving_walk(2.0, 0.05, 0.1);
  deliver_late(pf, events, 0.0, kR);
  const Pose2 before = pf.pose();
  const Eigen::Matrix3d cov_before = pf.covariance();
  const Pose2 far{before.x + 10.0, before.y, before.theta};
  EXPECT_EQ(pf.add_estimate(pf.time(), far, kR), FusionOutcome::Gated);
  EXPECT_POSE_NEAR(pf.pose(), before, 0.0, 0.0);
  EXPECT_EQ(pf.covariance(), cov_before);
}

TEST(ParticleFusion, MalformedInputIsRefusedAndLeavesTheStateAlone) {
  ParticleFusion pf, twin;
  for (ParticleFusion* f : {&pf, &twin}) {
    f->add_estimate(0.0, {1.0, 2.0, 0.5}, kR);
    f->add_odometry(0.0, {0.3, 0.0, 0.0});
  }
  const Pose2 before = pf.pose();
  EXPECT_EQ(pf.add_odometry(0.1, {kNaN, 0.0, 0.0}), FusionOutcome::Invalid);
  EXPECT_EQ(pf.add_odometry(kNaN, {0.0, 0.0, 0.0}), FusionOutcome::Invalid);
  EXPECT_EQ(pf.add_odometry(0.1, {11.0, 0.0, 0.0}), FusionOutcome::Invalid);
  EXPECT_EQ(pf.add_odometry(0.1, {0.0, 0.0, 25.0}), FusionOutcome::Invalid);
  EXPECT_EQ(pf.add_estimate(0.0, {kNaN, 2.0, 0.5}, kR), FusionOutcome::Invalid);
  EXPECT_EQ(pf.add_estimate(kNaN, {1.0, 2.0, 0.5}, kR), FusionOutcome::Invalid);
  Eigen::Matrix3d nan_r = kR;
  nan_r(1, 1) = kNaN;
  EXPECT_EQ(pf.add_estimate(0.0, {1.0, 2.0, 0.5}, nan_r), FusionOutcome::Invalid);
  Eigen::Matrix3d indefinite = kR;
  indefinite(2, 2) = -0.01;
  EXPECT_EQ(pf.add_estimate(0.0, {1.0, 2.0, 0.5}, indefinite), FusionOutcome::Invalid);
  EXPECT_EQ(pf.restore(0.0, {1.0, kNaN, 0.5}, kR), FusionOutcome::Invalid);
  EXPECT_EQ(pf.add_estimate(100.0, {1.0, 2.0, 0.5}, kR), FusionOutcome::Invalid) << "stamp far ahead";
  EXPECT_POSE_NEAR(pf.pose(), before, 0.0, 0.0);
  EXPECT_EQ(pf.buffered(), 2u);
  EXPECT_TRUE(same_particles(pf, twin));
  // Nothing was drawn from the random stream either: the next steps stay identical to the twin's.
  for (ParticleFusion* f : {&pf, &twin}) f->add_odometry(0.5, {0.3, 0.0, 0.0});
  EXPECT_TRUE(same_particles(pf, twin));
}

TEST(ParticleFusion, OdometryGoingBackwardsIsDropped) {
  ParticleFusion pf({}, sparse_odometry());
  pf.add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  ASSERT_EQ(pf.add_odometry(0.0, {1.0, 0.0, 0.0}), FusionOutcome::Predicted);
  ASSERT_EQ(pf.add_odometry(1.0, {1.0, 0.0, 0.0}), FusionOutcome::Predicted);
  const Pose2 before = pf.pose();
  EXPECT_EQ(pf.add_odometry(0.5, {-1.0, 0.0, 0.0}), FusionOutcome::Backwards);
  EXPECT_POSE_NEAR(pf.pose(), before, 0.0, 0.0);
  EXPECT_NEAR(pf.time(), 1.0, 1e-12);
  EXPECT_EQ(pf.add_odometry(5000.0, {1.0, 0.0, 0.0}), FusionOutcome::Jumped);
  // The zero-order hold keeps the velocity of the sample at 1.0 s, not the dropped ones.
  ASSERT_EQ(pf.add_odometry(1.5, {1.0, 0.0, 0.0}), FusionOutcome::Predicted);
  EXPECT_NEAR(pf.pose().x, 1.5, 0.1);
}

TEST(ParticleFusion, EstimatesOlderThanTheWindowAreTooOld) {
  FusionHistoryConfig history;
  history.buffer_seconds = 1.0;
  ParticleFusion pf({}, history);
  pf.add_estimate(0.0, {0.0, 0.0, 0.0}, kR);
  for (int k = 0; k <= 300; ++k) pf.add_odometry(0.01 * k, {0.5, 0.0, 0.0});
  const Pose2 before = pf.pose();
  EXPECT_EQ(pf.add_estimate(1.5, {0.75, 0.2, 0.0}, kR), FusionOutcome::TooOld);
  EXPECT_POSE_NEAR(pf.pose(), before, 0.0, 0.0);
  EXPECT_EQ(pf.add_estimate(2.5, {1.25, 0.2, 0.0}, kR), FusionOutcome::Applied);
  EXPECT_LE(pf.buffered(), 110u);
}

TEST(ParticleFusion, RestoreAndResetPlaceTheCloud) {
  ParticleFusion pf({}, sparse_odometry());
  for (int k = 0; k <= 100; ++k) pf.add_odometry(0.01 * k, {1.0, 0.0, 0.0});
  ASSERT_FALSE(pf.initialized());
  EXPECT_EQ(pf.restore(0.5, {12.0, 0.0, 0.0}, kR), FusionOutcome::Reset);
  EXPECT_NEAR(pf.pose().x, 12.5, 0.05);
  pf.reset({3.0, -1.0, M_PI / 2.0}, kR, 10.0);
  EXPECT_EQ(pf.buffered(), 0u);
  // Centred on it: exact in x and y; theta is a circular mean of a linearly centred spread.
  EXPECT_POSE_NEAR(pf.pose(), (Pose2{3.0, -1.0, M_PI / 2.0}), 1e-9, 1e-3);
  EXPECT_NEAR(pf.covariance()(0, 0), kR(0, 0), 0.5 * kR(0, 0));
  EXPECT_EQ(pf.add_estimate(9.0, {3.0, -1.0, M_PI / 2.0}, kR), FusionOutcome::TooOld);
  pf.add_odometry(10.0, {1.0, 0.0, 0.0});
  pf.add_odometry(10.5, {1.0, 0.0, 0.0});
  EXPECT_POSE_NEAR(pf.pose(), (Pose2{3.0, -0.5, M_PI / 2.0}), 0.1, 0.1);
}

TEST(ParticleFusion, TheSameSeedRepeatsARunAndAnotherSeedDoesNot) {
  const auto events = curving_walk(2.0, 0.05, 0.1);
  ParticleFusionConfig other;
  other.seed = 2;
  ParticleFusion a, b, c(other);
  deliver_late(a, events, 0.05, kR);
  deliver_late(b, events, 0.05, kR);
  deliver_late(c, events, 0.05, kR);
  EXPECT_TRUE(same_particles(a, b));
  EXPECT_POSE_NEAR(a.pose(), b.pose(), 0.0, 0.0);
  EXPECT_FALSE(same_particles(a, c));
  EXPECT_NE(a.pose().x, c.pose().x);
}

TEST(ParticleFusion, ResamplesWhenTheEffectiveSampleSizeDrops) {
  ParticleFusion pf;
  pf.add_estimate(0.0, {0.0, 0.0, 0.0}, Eigen::Vector3d(0.25, 0.25, 0.1).asDiagonal());
  EXPECT_NEAR(pf.effective_sample_size(), 200.0, 1e-9);
  pf.add_odometry(0.0, {0.0, 0.0, 0.0});
  // A far more precise estimate leaves few heavy particles: resampled to equal weights.
  ASSERT_EQ(pf.add_estimate(0.0, {0.1, 0.0, 0.0}, Eigen::Vector3d(0.001, 0.001, 0.001).asDiagonal()),
            FusionOutcome::Applied);
  EXPECT_NEAR(pf.effective_sample_size(), 200.0, 1e-9);
  EXPECT_LT(pf.covariance()(0, 0), 0.05);
}

struct BadField {
  const char* name;
  void (*spoil)(ParticleFusionConfig&);
};

class ParticleFusionConfigErrors : public ::testing::TestWithParam<BadField> {};

TEST_P(ParticleFusionConfigErrors, NameTheField) {
  ParticleFusionConfig config;
  GetParam().spoil(config);
  ASSERT_TRUE(config.check().has_value());
  EXPECT_EQ(config.check()->first, GetParam().name);
  try {
    ParticleFusion pf(config);
    FAIL() << "accepted a bad " << GetParam().name;
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(std::string("ParticleFusionConfig.") + GetParam().name));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Fields, ParticleFusionConfigErrors,
    ::testing::Values(
        BadField{"particles", [](ParticleFusionConfig& c) { c.particles = 1; }},
        BadField{"position_noise_density", [](ParticleFusionConfig& c) { c.position_noise_density = 0; }},
        BadField{"heading_noise_density", [](ParticleFusionConfig& c) { c.heading_noise_density = kNaN; }},
        BadField{"max_prediction_step", [](ParticleFusionConfig& c) { c.max_prediction_step = -1; }},
        BadField{"resample_threshold", [](ParticleFusionConfig& c) { c.resample_threshold = 1.5; }},
        BadField{"mahalanobis_gate", [](ParticleFusionConfig& c) { c.mahalanobis_gate = -1; }},
        BadField{"reset_after_rejections", [](ParticleFusionConfig& c) { c.reset_after_rejections = -2; }}),
    [](const auto& test_info) { return std::string(test_info.param.name); });

TEST(ParticleFusion, TheFactoryBuildsTheChosenFilter) {
  PoseFusionConfig config;
  EXPECT_NE(dynamic_cast<EkfFusion*>(make_pose_fusion(config).get()), nullptr);
  config.filter = FusionFilter::Particle;
  config.particle.particles = 50;
  const auto fusion = make_pose_fusion(config);
  const auto* pf = dynamic_cast<ParticleFusion*>(fusion.get());
  ASSERT_NE(pf, nullptr);
  EXPECT_EQ(pf->particle_count(), 50);
  config.particle.particles = 0;
  EXPECT_THROW(make_pose_fusion(config), std::invalid_argument);
  EXPECT_EQ(fusion_filter_from_string("particle"), FusionFilter::Particle);
  EXPECT_EQ(fusion_filter_from_string("pf"), std::nullopt);
}

TEST(ParticleFusion, SteadyStateAllocatesNothing) {
  const auto events = curving_walk(3.0, 0.05, 0.1);
  ParticleFusion pf;
  deliver_late(pf, events, 0.0, kR);  // warm up; the 2 s window is full after 2 s
  const long before = test::allocation_count.load();
  for (int k = 301; k < 1000; ++k) {
    pf.add_odometry(0.01 * k, {0.5, 0.0, 0.1});
    if (k % 10 == 0) pf.add_estimate(0.01 * k - 0.1, pf.pose(), kR);
    if (k % 97 == 0) pf.add_estimate(0.01 * k, {pf.pose().x + 10.0, 0.0, 0.0}, kR);  // gated
  }
  pf.reset(pf.pose(), kR, 10.0);
  pf.add_odometry(10.01, {0.5, 0.0, 0.1});
  EXPECT_EQ(test::allocation_count.load() - before, 0);
}

}  // namespace
}  // namespace ilm
