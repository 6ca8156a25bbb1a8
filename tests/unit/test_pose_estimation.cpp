// Property tests of the closed-form pose estimators (paper, "Pose Estimation") against exact
// synthetic data, the weighted least-squares optimality of Kabsch, input checking, and the
// first-order covariance against a Monte-Carlo estimate.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ilm/core/estimation/pose_estimation.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

using test::make_pairs;
using test::make_rng;
using test::PointPairs;
using test::random_pose;
using test::uniform;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<double> random_weights(std::mt19937& rng, int n) {
  std::vector<double> w;
  for (int i = 0; i < n; ++i) w.push_back(uniform(rng, 0.05, 5.0));
  return w;
}

PoseFit fit(PoseEstimator method, const PointPairs& pairs, const std::vector<double>& weights) {
  return estimate_pose(method, pairs.body.data(), pairs.world.data(),
                       weights.empty() ? nullptr : weights.data(), pairs.size());
}

double weighted_sq_error(const Pose2& pose, const PointPairs& pairs, const std::vector<double>& weights) {
  double sum = 0.0;
  for (int i = 0; i < pairs.size(); ++i)
    sum += weights[i] * (pose.transform(pairs.body[i]) - pairs.world[i]).squaredNorm();
  return sum;
}

/// Headings anywhere, one in four of them within 1e-9 of +-pi.
Pose2 random_pose_near_wrap(std::mt19937& rng, int i) {
  Pose2 pose = random_pose(rng);
  const double near_pi[] = {M_PI, -M_PI, M_PI - 1e-9, -M_PI + 1e-9};
  if (i % 4 == 0) pose.theta = near_pi[(i / 4) % 4];
  return pose;
}

class PoseEstimatorTest : public ::testing::TestWithParam<PoseEstimator> {};

TEST_P(PoseEstimatorTest, RecoversNoiselessPoseExactly) {
  auto rng = make_rng();
  std::uniform_int_distribution<int> pair_count(2, 12);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 truth = random_pose_near_wrap(rng, i);
    const PointPairs pairs = make_pairs(truth, pair_count(rng), rng);
    const PoseFit result = fit(GetParam(), pairs, random_weights(rng, pairs.size()));
    ASSERT_EQ(result.status, PoseFitStatus::Ok) << "instance " << i;
    ASSERT_POSE_NEAR(result.pose, truth, 1e-9, 1e-9) << "instance " << i << ", " << pairs.size() << " pairs";
    EXPECT_LE(std::abs(result.pose.theta), M_PI);
  }
}

TEST_P(PoseEstimatorTest, ErrorUnderUniformHalfMetreNoiseIsBounded) {
  auto rng = make_rng();
  std::uniform_int_distribution<int> pair_count(4, 12);
  double sum_sq_position = 0.0, max_position = 0.0, max_heading = 0.0;
  const int instances = 1000;
  for (int i = 0; i < instances; ++i) {
    const Pose2 truth = random_pose(rng);
    const PointPairs pairs = make_pairs(truth, pair_count(rng), rng, 0.5);
    const PoseFit result = fit(GetParam(), pairs, {});
    ASSERT_EQ(result.status, PoseFitStatus::Ok) << "instance " << i;
    const double e = position_distance(result.pose, truth);
    sum_sq_position += e * e;
    max_position = std::max(max_position, e);
    max_heading = std::max(max_heading, heading_distance(result.pose, truth));
  }
  EXPECT_LT(std::sqrt(sum_sq_position / instances), 0.3);
  EXPECT_LT(max_position, 1.5);
  EXPECT_LT(max_heading, 0.35);
}

TEST_P(PoseEstimatorTest, PairWithZeroWeightIsIgnored) {
  auto rng = make_rng();
  for (int i = 0; i < 100; ++i) {
    const PointPairs clean = make_pairs(random_pose(rng), 5, rng, 0.3);
    std::vector<double> weights = random_weights(rng, clean.size());
    const PoseFit reference = fit(GetParam(), clean, weights);
    PointPairs with_outlier = clean;
    with_outlier.body.insert(with_outlier.body.begin() + i % 5, Eigen::Vector2d(2.0, 1.0));
    with_outlier.world.insert(with_outlier.world.begin() + i % 5, Eigen::Vector2d(90.0, -70.0));
    weights.insert(weights.begin() + i % 5, 0.0);
    const PoseFit result = fit(GetParam(), with_outlier, weights);
    ASSERT_EQ(reference.status, PoseFitStatus::Ok);
    ASSERT_EQ(result.status, PoseFitStatus::Ok);
    EXPECT_POSE_NEAR(result.pose, reference.pose, 1e-9, 1e-9) << "instance " << i;
  }
}

TEST_P(PoseEstimatorTest, FewerThanTwoWeightedPairsAreTooFewPoints) {
  auto rng = make_rng();
  const PointPairs pairs = make_pairs(random_pose(rng), 3, rng);
  EXPECT_EQ(estimate_pose(GetParam(), nullptr, nullptr, nullptr, 0).status, PoseFitStatus::TooFewPoints);
  EXPECT_EQ(estimate_pose(GetParam(), pairs.body.data(), pairs.world.data(), nullptr, 1).status,
            PoseFitStatus::TooFewPoints);
  EXPECT_EQ(fit(GetParam(), pairs, {0.0, 2.0, 0.0}).status, PoseFitStatus::TooFewPoints);
  EXPECT_EQ(fit(GetParam(), pairs, {0.0, 0.0, 0.0}).status, PoseFitStatus::TooFewPoints);
}

TEST_P(PoseEstimatorTest, CoincidentBodyPointsAreDegenerate) {
  auto rng = make_rng();
  for (int n : {2, 3, 8}) {
    PointPairs pairs = make_pairs(random_pose(rng), n, rng, 0.5);
    for (auto& p : pairs.body) p = Eigen::Vector2d(2.5, -1.25);
    EXPECT_EQ(fit(GetParam(), pairs, {}).status, PoseFitStatus::Degenerate) << n << " pairs";
    EXPECT_EQ(fit(GetParam(), pairs, random_weights(rng, n)).status, PoseFitStatus::Degenerate)
        << n << " pairs";
  }
}

TEST_P(PoseEstimatorTest, NonFiniteCoordinatesOrBadWeightsAreInvalidInput) {
  auto rng = make_rng();
  const PointPairs good = make_pairs(random_pose(rng), 4, rng);
  const std::vector<double> unit(4, 1.0);
  for (double bad : {kNaN, kInf, -kInf}) {
    for (int axis = 0; axis < 2; ++axis) {
      PointPairs body = good, world = good;
      body.body[2](axis) = bad;
      world.world[1](axis) = bad;
      EXPECT_EQ(fit(GetParam(), body, unit).status, PoseFitStatus::InvalidInput) << "body " << bad;
      EXPECT_EQ(fit(GetParam(), world, unit).status, PoseFitStatus::InvalidInput) << "world " << bad;
    }
  }
  for (double bad_weight : {-1.0, -1e-12, kNaN, kInf}) {
    std::vector<double> weights = unit;
    weights[3] = bad_weight;
    EXPECT_EQ(fit(GetParam(), good, weights).status, PoseFitStatus::InvalidInput) << "weight " << bad_weight;
  }
}

TEST_P(PoseEstimatorTest, NeverThrowsAndOkMeansAFinitePose) {
  auto rng = make_rng();
  const double values[] = {0.0, 1.0, -3.0, 1e-300, 1e150, -1e150, 1e300, kNaN, kInf};
  std::uniform_int_distribution<int> pick(0, 8), pair_count(0, 6);
  for (int i = 0; i < 2000; ++i) {
    PointPairs pairs;
    std::vector<double> weights;
    const int n = pair_count(rng);
    for (int k = 0; k < n; ++k) {
      pairs.body.emplace_back(values[pick(rng)], values[pick(rng)]);
      pairs.world.emplace_back(values[pick(rng)], values[pick(rng)]);
      weights.push_back(std::abs(values[pick(rng)]));
    }
    PoseFit result;
    EXPECT_NO_THROW(result = fit(GetParam(), pairs, weights));
    if (result.status == PoseFitStatus::Ok) {
      EXPECT_TRUE(result.pose.is_finite()) << "instance " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, PoseEstimatorTest,
                         ::testing::Values(PoseEstimator::Kabsch, PoseEstimator::Dlt),
                         [](const auto& test_info) {
                           return std::string(test_info.param == PoseEstimator::Kabsch ? "Kabsch" : "Dlt");
                         });

TEST(Kabsch, IsTheWeightedLeastSquaresOptimum) {
  auto rng = make_rng();
  for (int i = 0; i < 200; ++i) {
    const PointPairs pairs = make_pairs(random_pose(rng), 3 + i % 8, rng, 0.5);
    const std::vector<double> weights = random_weights(rng, pairs.size());
    const PoseFit result = fit(PoseEstimator::Kabsch, pairs, weights);
    ASSERT_EQ(result.status, PoseFitStatus::Ok);
    const double best = weighted_sq_error(result.pose, pairs, weights);
    for (double step : {1e-4, 1e-3, 1e-2, 1e-1}) {
      for (int k = 0; k < 20; ++k) {
        Pose2 perturbed = result.pose;
        perturbed.x += step * uniform(rng, -1.0, 1.0);
        perturbed.y += step * uniform(rng, -1.0, 1.0);
        perturbed.theta += step * uniform(rng, -1.0, 1.0);
        EXPECT_GE(weighted_sq_error(perturbed, pairs, weights), best * (1.0 - 1e-12))
            << "instance " << i << ", step " << step;
      }
    }
    // Nothing else can do better either, in particular not the DLT.
    const PoseFit dlt = fit(PoseEstimator::Dlt, pairs, weights);
    ASSERT_EQ(dlt.status, PoseFitStatus::Ok);
    EXPECT_GE(weighted_sq_error(dlt.pose, pairs, weights), best * (1.0 - 1e-12)) << "instance " << i;
  }
}

TEST(TranslationOnlyFit, IsExactWithOnePair) {
  auto rng = make_rng();
  for (int i = 0; i < 100; ++i) {
    const Pose2 truth = random_pose_near_wrap(rng, i);
    const PointPairs pairs = make_pairs(truth, 1, rng);
    const double weight = 0.7;
    const PoseFit result =
        translation_only_fit(truth.theta, pairs.body.data(), pairs.world.data(), &weight, 1);
    ASSERT_EQ(result.status, PoseFitStatus::Ok);
    EXPECT_POSE_NEAR(result.pose, truth, 1e-9, 1e-12);
  }
  const PointPairs pairs = make_pairs(Pose2{}, 1, rng);
  EXPECT_EQ(translation_only_fit(kNaN, pairs.body.data(), pairs.world.data(), nullptr, 1).status,
            PoseFitStatus::InvalidInput);
  EXPECT_EQ(translation_only_fit(0.0, nullptr, nullptr, nullptr, 0).status, PoseFitStatus::TooFewPoints);
}

Eigen::Matrix3d covariance_of(const Pose2& pose, const PointPairs& pairs, double min_sigma) {
  return fit_covariance(pose, pairs.body.data(), pairs.world.data(), nullptr, pairs.size(), min_sigma);
}

TEST(FitCovariance, IsSymmetricPositiveDefinite) {
  auto rng = make_rng();
  for (int i = 0; i < 200; ++i) {
    const PointPairs pairs = make_pairs(random_pose(rng), 2 + i % 11, rng, i % 2 ? 0.5 : 0.0);
    const std::vector<double> weights = random_weights(rng, pairs.size());
    const PoseFit result = fit(PoseEstimator::Kabsch, pairs, weights);
    ASSERT_EQ(result.status, PoseFitStatus::Ok);
    const Eigen::Matrix3d cov = fit_covariance(result.pose, pairs.body.data(), pairs.world.data(),
                                               weights.data(), pairs.size(), 0.01);
    EXPECT_LE((cov - cov.transpose()).cwiseAbs().maxCoeff(), 1e-12 * cov.cwiseAbs().maxCoeff()) << i;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues().minCoeff(), 0.0) << i;
  }
}

TEST(FitCovariance, NoiselessDataIsFlooredAtMinSigma) {
  auto rng = make_rng();
  for (int i = 0; i < 100; ++i) {
    const Pose2 truth = random_pose(rng);
    const PointPairs pairs = make_pairs(truth, 2 + i % 11, rng);
    const Eigen::Matrix3d cov = covariance_of(truth, pairs, 0.05);
    // Position variance of n unit-weight points with sigma = 0.05 cannot be below sigma^2 / n.
    const double bound = 0.05 * 0.05 / pairs.size();
    EXPECT_GE(cov(0, 0), bound * (1.0 - 1e-9)) << pairs.size() << " pairs";
    EXPECT_GE(cov(1, 1), bound * (1.0 - 1e-9)) << pairs.size() << " pairs";
    EXPECT_GT(cov(2, 2), 0.0);
    // The floor is what sets the scale: twice the sigma, four times the covariance.
    EXPECT_LE((covariance_of(truth, pairs, 0.1) - 4.0 * cov).cwiseAbs().maxCoeff(), 1e-9 * cov.norm());
  }
}

TEST(FitCovariance, CoincidentBodyPointsLeaveTheHeadingUnobservable) {
  const Pose2 pose{1.0, 2.0, 0.3};
  const std::vector<Eigen::Vector2d> body(3, Eigen::Vector2d(2.0, 1.0));
  std::vector<Eigen::Vector2d> world;
  for (const auto& b : body) world.push_back(pose.transform(b));
  // One point seen three times fixes the position but not the heading: the huge variance says so.
  EXPECT_GE(fit_covariance(pose, body.data(), world.data(), nullptr, 3, 0.3).diagonal().minCoeff(), 1e6);
  const std::vector<double> no_weight(3, 0.0);
  EXPECT_GE(fit_covariance(pose, body.data(), world.data(), no_weight.data(), 3, 0.3).diagonal().minCoeff(),
            1e6);
  // Two points 1 cm apart do fix the heading, poorly: sigma 0.3 m over a 1 cm baseline is about
  // 40 rad, a variance in the thousands, while the position stays near sigma^2 / 2 per axis.
  std::vector<Eigen::Vector2d> close_body{{2.0, 1.0}, {2.0, 1.01}};
  std::vector<Eigen::Vector2d> close_world{pose.transform(close_body[0]), pose.transform(close_body[1])};
  const Eigen::Matrix3d cov = fit_covariance(pose, close_body.data(), close_world.data(), nullptr, 2, 0.3);
  EXPECT_GT(cov(2, 2), 1e2);
  EXPECT_LT(cov(2, 2), 1e5);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues().minCoeff(), 0.0);
}

TEST(FitCovariance, ShrinksAsPairsAreAdded) {
  auto rng = make_rng();
  // Noiseless data at the floor: each added pair adds information, so the trace never grows.
  for (int i = 0; i < 50; ++i) {
    const Pose2 truth = random_pose(rng);
    const PointPairs all = make_pairs(truth, 12, rng);
    double previous_trace = kInf;
    for (int n = 2; n <= 12; ++n) {
      PointPairs prefix;
      prefix.body.assign(all.body.begin(), all.body.begin() + n);
      prefix.world.assign(all.world.begin(), all.world.begin() + n);
      const double trace = covariance_of(truth, prefix, 0.05).trace();
      EXPECT_LE(trace, previous_trace * (1.0 + 1e-12)) << n << " pairs";
      previous_trace = trace;
    }
  }
  // Noisy data: on average over many draws, more pairs give a smaller trace.
  double previous_mean = kInf;
  for (int n : {3, 6, 12}) {
    double sum = 0.0;
    for (int i = 0; i < 300; ++i) {
      const PointPairs pairs = make_pairs(random_pose(rng), n, rng, 0.5);
      const PoseFit result = fit(PoseEstimator::Kabsch, pairs, {});
      ASSERT_EQ(result.status, PoseFitStatus::Ok);
      sum += covariance_of(result.pose, pairs, 1e-3).trace();
    }
    EXPECT_LT(sum / 300, previous_mean) << n << " pairs";
    previous_mean = sum / 300;
  }
}

TEST(FitCovariance, MatchesTheMonteCarloCovarianceOfKabsch) {
  auto rng = make_rng();
  const Pose2 truth{1.0, -2.0, 2.5};
  const PointPairs noiseless = make_pairs(truth, 6, rng);
  const int draws = 4000;
  std::vector<Eigen::Vector3d> errors;
  Eigen::Matrix3d predicted = Eigen::Matrix3d::Zero();
  for (int i = 0; i < draws; ++i) {
    PointPairs pairs = noiseless;
    for (auto& p : pairs.world) p += Eigen::Vector2d(uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5));
    const PoseFit result = fit(PoseEstimator::Kabsch, pairs, {});
    ASSERT_EQ(result.status, PoseFitStatus::Ok);
    errors.emplace_back(result.pose.x - truth.x, result.pose.y - truth.y,
                        wrap_angle(result.pose.theta - truth.theta));
    predicted += covariance_of(result.pose, pairs, 1e-3) / draws;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& e : errors) mean += e / draws;
  Eigen::Matrix3d empirical = Eigen::Matrix3d::Zero();
  for (const auto& e : errors) empirical += (e - mean) * (e - mean).transpose() / (draws - 1);
  // Compare in the predicted metric: every eigenvalue of L^-1 C_emp L^-T must be within 1.25x of 1 (first
  // order is nearly exact here).
  const Eigen::Matrix3d l_inv = predicted.llt().matrixL().solve(Eigen::Matrix3d::Identity());
  const Eigen::Vector3d ratios =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(l_inv * empirical * l_inv.transpose()).eigenvalues();
  EXPECT_GT(ratios.minCoeff(), 1.0 / 1.25) << "ratios " << ratios.transpose();
  EXPECT_LT(ratios.maxCoeff(), 1.25) << "ratios " << ratios.transpose();
}

}  // namespace
}  // namespace ilm
