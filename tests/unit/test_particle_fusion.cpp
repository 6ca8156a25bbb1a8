// ParticleFusion's own cases (paper, "Filtering": the particle-filter alternative to the EKF
// fusion; the PoseFusion contract both filters pass: test_pose_fusion_contract.cpp): it tracks like
// EkfFusion on exact data, malformed input leaves the random stream alone, reset centres the cloud,
// a seed repeats a run, it resamples when the weights degenerate, the config names a bad field, and
// the factory builds the filter the config chooses. Accuracy on simulated trajectories:
// test_particle_fusion_tracking.cpp.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "fusion_test_helpers.hpp"
#include "ilm/core/fusion/ekf_fusion.hpp"
#include "ilm/core/fusion/particle_fusion.hpp"
#include "ilm/core/fusion/pose_fusion_factory.hpp"

namespace ilm {
namespace {

using test::curving_walk;
using test::deliver_late;
using test::WalkEvent;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Eigen::Matrix3d kR = Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal();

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
  for (const WalkEvent& e : events) {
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

TEST(ParticleFusion, MalformedInputDrawsNothingFromTheRandomStream) {
  // The contract: malformed input leaves the state alone. Here: it leaves every particle and the
  // random stream alone too, so that the next steps stay identical to a twin's.
  ParticleFusion pf, twin;
  for (ParticleFusion* f : {&pf, &twin}) {
    f->add_estimate(0.0, {1.0, 2.0, 0.5}, kR);
    f->add_odometry(0.0, {0.3, 0.0, 0.0});
  }
  EXPECT_EQ(pf.add_odometry(0.1, {kNaN, 0.0, 0.0}), FusionOutcome::Invalid);
  EXPECT_EQ(pf.add_odometry(0.1, {11.0, 0.0, 0.0}), FusionOutcome::Invalid);
  EXPECT_EQ(pf.add_estimate(0.0, {kNaN, 2.0, 0.5}, kR), FusionOutcome::Invalid);
  Eigen::Matrix3d indefinite = kR;
  indefinite(2, 2) = -0.01;
  EXPECT_EQ(pf.add_estimate(0.0, {1.0, 2.0, 0.5}, indefinite), FusionOutcome::Invalid);
  EXPECT_EQ(pf.restore(0.0, {1.0, kNaN, 0.5}, kR), FusionOutcome::Invalid);
  EXPECT_EQ(pf.add_estimate(100.0, {1.0, 2.0, 0.5}, kR), FusionOutcome::Invalid) << "stamp far ahead";
  EXPECT_TRUE(same_particles(pf, twin));
  for (ParticleFusion* f : {&pf, &twin}) f->add_odometry(0.5, {0.3, 0.0, 0.0});
  EXPECT_TRUE(same_particles(pf, twin));
}
TEST(ParticleFusion, ResetCentresTheCloudOnThePose) {
  ParticleFusion pf;
  for (int k = 0; k <= 100; ++k) pf.add_odometry(0.01 * k, {1.0, 0.0, 0.0});
  pf.reset({3.0, -1.0, M_PI / 2.0}, kR, 10.0);
  // Centred on it: exact in x and y; theta is a circular mean of a linearly centred spread.
  EXPECT_POSE_NEAR(pf.pose(), (Pose2{3.0, -1.0, M_PI / 2.0}), 1e-9, 1e-3);
  EXPECT_NEAR(pf.covariance()(0, 0), kR(0, 0), 0.5 * kR(0, 0));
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

}  // namespace
}  // namespace ilm
