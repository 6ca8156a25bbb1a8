// aMCL building blocks against oracles: the motion update without noise against the paper's motion
// model and the EKF's independent implementation, the noise against its configured variance,
// low-variance resampling (Probabilistic Robotics Table 4.4) against the expected counts, the
// measurement floor, cluster-aware estimates of split clouds, validate() and allocation-free updates.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <stdexcept>

#include "allocation_counter.hpp"
#include "ilm/core/amcl/amcl.hpp"
#include "ilm/sim/camera.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

std::vector<AmclParticle> cloud_around(const Pose2& centre, int n, double spread, std::mt19937& rng,
                                       double heading_spread = 0.05) {
  std::vector<AmclParticle> out;
  for (int i = 0; i < n; ++i)
    out.push_back(
        {{centre.x + test::uniform(rng, -spread, spread), centre.y + test::uniform(rng, -spread, spread),
          wrap_angle(centre.theta + test::uniform(rng, -heading_spread, heading_spread))},
         1.0});
  return out;
}

AmclConfig noiseless_motion() {
  AmclConfig c;
  c.motion = {0.0, 0.0, 0.0, 0.0, 0.0};
  return c;
}

TEST(AmclMotion, WithoutNoiseEveryParticleFollowsTheExactModel) {
  auto rng = test::make_rng();
  Amcl amcl(test::adult_map(), noiseless_motion());
  std::vector<AmclParticle> start;
  for (int i = 0; i < 200; ++i) start.push_back({test::random_pose(rng), 1.0});
  amcl.set_particles(start);
  const Odometry u{0.7, -0.2, 0.9};
  amcl.motion_update(u, 0.05);
  for (int i = 0; i < 200; ++i) {
    // Oracle: the EKF's prediction of the same model (PoseEkf::predict_step), written separately.
    PoseEkf ekf;
    ekf.reset(start[static_cast<std::size_t>(i)].pose, Eigen::Matrix3d::Identity());
    ekf.predict(u, 0.05);
    ASSERT_POSE_NEAR(amcl.particles()[static_cast<std::size_t>(i)].pose, ekf.pose(), 1e-12, 1e-12);
  }
}

TEST(AmclMotion, ExactModelByHand) {
  // Facing +y, walking 1 m/s forward and 0.5 m/s to the left for 0.1 s: +0.1 m in y, -0.05 m in x.
  const Pose2 moved = apply_motion({1.0, 2.0, M_PI / 2.0}, {1.0, 0.5, 0.2}, 0.1);
  EXPECT_POSE_NEAR(moved, (Pose2{0.95, 2.1, M_PI / 2.0 + 0.02}), 1e-12, 1e-12);
}

TEST(AmclMotion, StandingNoiseHasTheConfiguredVariance) {
  AmclConfig c = noiseless_motion();
  c.particles = 4000;
  c.motion.translation_per_second = 0.02;  // [m^2/s]
  c.motion.rotation_per_second = 0.01;     // [rad^2/s]
  Amcl amcl(test::adult_map(), c);
  amcl.set_particles(std::vector<AmclParticle>(4000, AmclParticle{{0.0, 0.0, 0.0}, 1.0}));
  amcl.motion_update({0.0, 0.0, 0.0}, 0.5);
  double sx = 0.0, sy = 0.0, st = 0.0;
  for (const AmclParticle& p : amcl.particles()) {
    sx += p.pose.x * p.pose.x;
    sy += p.pose.y * p.pose.y;
    st += p.pose.theta * p.pose.theta;
  }
  EXPECT_NEAR(sx / 4000.0, 0.01, 0.0015);  // 0.02 m^2/s * 0.5 s, +-15 %
  EXPECT_NEAR(sy / 4000.0, 0.01, 0.0015);
  EXPECT_NEAR(st / 4000.0, 0.005, 0.00075);
}

TEST(AmclResampling, LowVarianceDrawsEachParticleFloorOrCeilOfItsExpectedCount) {
  auto rng = test::make_rng();
  for (int trial = 0; trial < 500; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 60), count = 1 + static_cast<int>(rng() % 300);
    std::vector<double> w(static_cast<std::size_t>(n));
    for (double& x : w)
      x = trial % 3 == 0 ? std::pow(test::uniform(rng, 0.0, 1.0), 6.0) : test::uniform(rng, 0.0, 1.0);
    const double total = std::accumulate(w.begin(), w.end(), 0.0);
    for (double& x : w) x /= total;
    std::vector<int> indices(static_cast<std::size_t>(count), -1), hits(static_cast<std::size_t>(n), 0);
    low_variance_resample(w.data(), n, count, test::uniform(rng, 0.0, 1.0), indices.data());
    for (int i : indices) {
      ASSERT_GE(i, 0);
      ASSERT_LT(i, n);
      ++hits[static_cast<std::size_t>(i)];
    }
    for (int i = 0; i < n; ++i) {
      const double expected = count * w[static_cast<std::size_t>(i)];
      ASSERT_GE(hits[static_cast<std::size_t>(i)], std::floor(expected - 1e-9))
          << "trial " << trial << " i " << i;
      ASSERT_LE(hits[static_cast<std::size_t>(i)], std::ceil(expected + 1e-9))
          << "trial " << trial << " i " << i;
    }
  }
}

TEST(AmclResampling, AveragedOverOffsetsTheCountsAreUnbiased) {
  const std::vector<double> w = {0.05, 0.3, 0.015, 0.335, 0.3};
  std::vector<double> mean(w.size(), 0.0);
  std::vector<int> indices(7);
  constexpr int kOffsets = 10000;
  for (int k = 0; k < kOffsets; ++k) {
    low_variance_resample(w.data(), 5, 7, (k + 0.5) / kOffsets, indices.data());
    for (int i : indices) mean[static_cast<std::size_t>(i)] += 1.0 / kOffsets;
  }
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_NEAR(mean[i], 7 * w[i], 1e-3) << i;
}

TEST(AmclResampling, EffectiveSampleSize) {
  const std::vector<double> uniform(10, 0.1), one_hot = {0, 0, 1, 0};
  EXPECT_NEAR(effective_sample_size(uniform.data(), 10), 10.0, 1e-12);
  EXPECT_NEAR(effective_sample_size(one_hot.data(), 4), 1.0, 1e-12);
}

TEST(AmclResampling, OnlyWhenTheEffectiveSampleSizeDrops) {
  auto rng = test::make_rng();
  const Pose2 truth{-2.0, 1.0, 0.3};
  const auto frame = sim::observations_of(sim::observe(test::adult_map(), truth, {}, {}, rng));
  ASSERT_GE(frame.size(), 3u);
  Amcl amcl(test::adult_map());
  // Identical particles explain the frame identically: N_eff stays M, nothing to resample.
  amcl.set_particles(std::vector<AmclParticle>(200, AmclParticle{truth, 1.0}));
  EXPECT_FALSE(amcl.measurement_update(0.0, frame).resampled);
  EXPECT_NEAR(amcl.estimate().effective_sample_size, 200.0, 1e-6);
  // A wide cloud: a few particles explain it, N_eff collapses, the set is resampled to equal weights.
  amcl.set_particles(cloud_around(truth, 200, 1.5, rng, 0.5));
  const AmclEstimate& e = amcl.measurement_update(0.05, frame);
  EXPECT_LT(e.effective_sample_size, 100.0);
  EXPECT_TRUE(e.resampled);
  for (const AmclParticle& p : amcl.particles()) EXPECT_DOUBLE_EQ(p.weight, 1.0 / 200.0);
}

TEST(AmclMeasurement, OneFalseDetectionBarelyChangesHowParticlesCompare) {
  auto rng = test::make_rng();
  const Pose2 truth{1.0, -1.0, 0.0}, off{1.8, -1.0, 0.0};
  const auto frame = sim::observations_of(sim::observe(test::adult_map(), truth, {}, {0.0}, rng));
  ASSERT_GE(frame.size(), 4u);
  // A false X that lands 1.75 m from the nearest X seen from the truth, 1.5 m from `off`: without
  // the floor it alone would shift the weight ratio by exp((3.06 - 2.26) / (2 sigma^2)) = 26.
  auto with_outlier = frame;
  with_outlier.push_back({LandmarkType::X, {3.0, 2.5}, 1.0});
  const auto ratio = [&](const std::vector<Observation>& observations) {
    AmclConfig two;
    two.particles = 2;  // N_eff >= 1 never drops below 0.5 * 2: the weights stay visible
    Amcl amcl(test::adult_map(), two);
    amcl.set_particles({{truth, 1.0}, {off, 1.0}});
    amcl.measurement_update(0.0, observations);
    return amcl.particles()[0].weight / amcl.particles()[1].weight;
  };
  const double clean = ratio(frame), dirty = ratio(with_outlier);
  EXPECT_GT(clean, 10.0) << "the true pose explains the true landmarks better";
  EXPECT_NEAR(std::log(dirty / clean), 0.0, std::log(1.5)) << "clean " << clean << ", with outlier " << dirty;
}

TEST(AmclMeasurement, InvalidObservationsLeaveTheSetUnchanged) {
  Amcl amcl(test::adult_map());
  const auto before = amcl.particles();
  const std::vector<Observation> frame = {{LandmarkType::L, {1.0, 0.0}, 1.0},
                                          {LandmarkType::T, {NAN, 0.0}, 1.0}};
  EXPECT_EQ(amcl.measurement_update(0.0, frame).status, AmclStatus::InvalidInput);
  for (std::size_t i = 0; i < before.size(); ++i) EXPECT_EQ(amcl.particles()[i].weight, before[i].weight);
}

TEST(AmclEstimate, ACloudSplitOverBothHalvesIsAmbiguousNotTheCentre) {
  auto rng = test::make_rng();
  const Pose2 pose{-3.0, 1.5, 0.4};
  auto cloud = cloud_around(pose, 100, 0.3, rng);
  for (const AmclParticle& p : cloud_around(mirrored_through_centre(pose), 100, 0.3, rng)) cloud.push_back(p);
  Amcl amcl(test::adult_map());
  amcl.set_particles(cloud);
  // The frame seen from `pose` is seen identically from its mirror image: both halves stay.
  const auto frame = sim::observations_of(sim::observe(test::adult_map(), pose, {}, {0.1}, rng));
  const AmclEstimate& e = amcl.measurement_update(0.0, frame);
  EXPECT_EQ(e.status, AmclStatus::Ambiguous);
  EXPECT_EQ(e.clusters, 2);
  EXPECT_GT(e.second_cluster_weight, 0.3);
  EXPECT_GT(std::hypot(e.pose.x, e.pose.y), 2.5) << "averaged into the centre spot";
  const double to_pose = position_distance(e.pose, pose),
               to_mirror = position_distance(e.pose, mirrored_through_centre(pose));
  EXPECT_LT(std::min(to_pose, to_mirror), 0.3);
}

TEST(AmclEstimate, OneClusterGivesItsWeightedMeanAndCovariance) {
  // Particles straddling heading +-pi: the circular mean is pi, an arithmetic one would be near 0.
  const std::vector<AmclParticle> cloud = {{{1.0, 1.0, M_PI - 0.1}, 1.0},
                                           {{1.2, 1.0, -M_PI + 0.1}, 1.0},
                                           {{1.0, 1.2, M_PI - 0.05}, 2.0},
                                           {{1.2, 1.2, -M_PI + 0.05}, 2.0}};
  Amcl amcl(test::adult_map());
  amcl.set_particles(cloud);  // copies fill the set: the weights keep their ratios
  const AmclEstimate& e = amcl.estimate();
  EXPECT_EQ(e.status, AmclStatus::Ok);
  EXPECT_EQ(e.clusters, 1);
  EXPECT_NEAR(e.best_cluster_weight, 1.0, 1e-12);
  EXPECT_POSE_NEAR(e.pose, (Pose2{1.1, 1.0 + 0.2 * 4.0 / 6.0, M_PI}), 1e-9, 1e-9);
  // Oracle: the weighted covariance written out for x (0.1 off either way) and theta.
  EXPECT_NEAR(e.covariance(0, 0), 0.01, 1e-9);
  const double var_theta = (2 * 0.01 + 4 * 0.0025) / 6.0;
  EXPECT_NEAR(e.covariance(2, 2), var_theta, 1e-3);
}

TEST(AmclEstimate, StartsOnBothOwnTouchLinesFacingTheField) {
  Amcl amcl(test::adult_map());
  const FieldDimensions f = FieldDimensions::adult_size();
  int left = 0;
  for (const AmclParticle& p : amcl.particles()) {
    EXPECT_LT(p.pose.x, 1.0);
    EXPECT_GT(p.pose.x, -f.field_length / 2.0 - 1.0);
    EXPECT_NEAR(std::abs(p.pose.y), f.field_width / 2.0, 1.2);
    const double facing = p.pose.y > 0 ? -M_PI / 2.0 : M_PI / 2.0;  // into the field
    EXPECT_LT(std::abs(wrap_angle(p.pose.theta - facing)), 0.8);
    left += p.pose.y > 0 ? 1 : 0;
  }
  EXPECT_EQ(left, 100);
  EXPECT_EQ(amcl.estimate().status, AmclStatus::Ambiguous) << "two touch lines, two hypotheses";
}

TEST(AmclNoAllocation, UpdatesAllocateNothingAfterConstruction) {
  auto rng = test::make_rng();
  std::vector<std::vector<Observation>> frames;
  for (int i = 0; i < 50; ++i)
    frames.push_back(
        sim::observations_of(sim::observe(test::adult_map(), test::random_pose(rng), {}, {}, rng)));
  Amcl amcl(test::adult_map());
  amcl.initialize_uniform();
  const long before = test::allocation_count.load();
  for (int i = 0; i < 200; ++i) {
    amcl.add_odometry(0.01 * i, {0.3, 0.0, 0.2});
    amcl.add_frame(0.01 * i + 0.005, frames[static_cast<std::size_t>(i % 50)]);
  }
  EXPECT_EQ(test::allocation_count.load() - before, 0);
}

struct BadConfig {
  const char* field;
  void (*mutate)(AmclConfig&);
};

class AmclConfigErrors : public ::testing::TestWithParam<BadConfig> {};

TEST_P(AmclConfigErrors, ValidateNamesTheField) {
  AmclConfig c;
  GetParam().mutate(c);
  ASSERT_TRUE(c.check().has_value());
  EXPECT_EQ(c.check()->first, GetParam().field);
  try {
    c.validate();
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().field), std::string::npos) << e.what();
  }
  EXPECT_THROW(Amcl(test::adult_map(), c), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(
    Fields, AmclConfigErrors,
    ::testing::Values(
        BadConfig{"particles", [](AmclConfig& c) { c.particles = 0; }},
        BadConfig{"motion.translation_per_second",
                  [](AmclConfig& c) { c.motion.translation_per_second = -1; }},
        BadConfig{"motion.rotation_per_radian", [](AmclConfig& c) { c.motion.rotation_per_radian = NAN; }},
        BadConfig{"measurement_sigma", [](AmclConfig& c) { c.measurement_sigma = 0; }},
        BadConfig{"likelihood_floor", [](AmclConfig& c) { c.likelihood_floor = 0; }},
        BadConfig{"resample_threshold", [](AmclConfig& c) { c.resample_threshold = 1.5; }},
        BadConfig{"alpha_slow", [](AmclConfig& c) { c.alpha_slow = 0.2; }},
        BadConfig{"alpha_fast", [](AmclConfig& c) { c.alpha_fast = 0; }},
        BadConfig{"cluster_heading_bins", [](AmclConfig& c) { c.cluster_heading_bins = 0; }},
        BadConfig{"significant_cluster_weight", [](AmclConfig& c) { c.significant_cluster_weight = 0.7; }}),
    [](const auto& test_info) {
      std::string name = test_info.param.field;
      for (char& ch : name) ch = ch == '.' ? '_' : ch;
      return name;
    });

TEST(AmclConfig, DefaultsAreValid) {
  EXPECT_FALSE(AmclConfig{}.check().has_value());
  EXPECT_EQ(AmclConfig{}.particles, 200);
}

}  // namespace
}  // namespace ilm
