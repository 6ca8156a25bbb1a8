// The pose fit's use of each observation's covariance (IlmConfig::covariance_weighting): points
// with a covariance are weighted by its inverse, which pulls the fit toward the precise points;
// points without one are weighted exactly as before.
#include <gtest/gtest.h>

#include <random>

#include "ilm/core/estimation/iterative_solver.hpp"
#include "ilm/sim/camera.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

using test::adult_map;

/// Frames whose points are noisy in proportion to their range, as a camera's are, each with the
/// covariance of that noise: sigma = 0.02 m + 0.05 x range, along the line of sight.
struct CameraLikeFrame {
  Pose2 truth;
  std::vector<Observation> observations;
};

std::vector<CameraLikeFrame> camera_like_frames(int count) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> ux(-6.0, 6.0), uy(-3.5, 3.5), ut(-M_PI, M_PI);
  std::normal_distribution<double> unit(0.0, 1.0);
  sim::CameraModel camera;
  camera.max_range = 9.0;
  sim::DetectionNoise none;
  none.position_noise = 0.0;
  std::vector<CameraLikeFrame> out;
  while (static_cast<int>(out.size()) < count) {
    CameraLikeFrame f;
    f.truth = {ux(rng), uy(rng), ut(rng)};
    for (const auto& d : sim::observe(adult_map(), f.truth, camera, none, rng)) {
      Observation o = d.observation;
      const double range = o.p_body.norm();
      const double sigma = 0.02 + 0.05 * range;
      const Eigen::Vector2d along = o.p_body / range;
      o.p_body += sigma * unit(rng) * along + 0.02 * unit(rng) * Eigen::Vector2d(-along.y(), along.x());
      o.covariance =
          sigma * sigma * along * along.transpose() + 0.02 * 0.02 * Eigen::Vector2d(-along.y(), along.x()) *
                                                          Eigen::Vector2d(-along.y(), along.x()).transpose();
      f.observations.push_back(o);
    }
    if (f.observations.size() >= 4) out.push_back(f);
  }
  return out;
}

double position_rmse(bool weighting, const std::vector<CameraLikeFrame>& frames) {
  IlmConfig config;
  config.covariance_weighting = weighting;
  IterativeSolver solver(adult_map(), config);
  double sum = 0.0;
  int n = 0;
  for (const auto& f : frames) {
    const SolveResult r = solver.solve(f.observations, f.truth);
    if (!r.ok()) continue;
    sum += position_distance(r.pose, f.truth) * position_distance(r.pose, f.truth);
    ++n;
  }
  EXPECT_GT(n, static_cast<int>(frames.size()) * 9 / 10);
  return std::sqrt(sum / n);
}

TEST(CovarianceWeights, PreciseNearPointsOutweighUncertainFarOnes) {
  const auto frames = camera_like_frames(400);
  const double weighted = position_rmse(true, frames), unit = position_rmse(false, frames);
  EXPECT_LT(weighted, 0.8 * unit) << "weighted " << weighted << " m, unit " << unit << " m";
}

TEST(CovarianceWeights, PointsWithoutCovarianceAreFittedAsBefore) {
  auto frames = camera_like_frames(100);
  for (auto& f : frames)
    for (auto& o : f.observations) o.covariance.setZero();
  IlmConfig on, off;
  on.covariance_weighting = true;
  off.covariance_weighting = false;
  IterativeSolver a(adult_map(), on), b(adult_map(), off);
  for (const auto& f : frames) {
    const SolveResult x = a.solve(f.observations, f.truth), y = b.solve(f.observations, f.truth);
    EXPECT_EQ(x.status, y.status);
    // Bit for bit: the paper-noise path must not move.
    EXPECT_EQ(x.pose.x, y.pose.x);
    EXPECT_EQ(x.pose.y, y.pose.y);
    EXPECT_EQ(x.pose.theta, y.pose.theta);
    EXPECT_EQ(x.covariance, y.covariance);
  }
}

TEST(CovarianceWeights, ACovarianceWithoutVarianceCountsAsNone) {
  auto frames = camera_like_frames(20);
  IterativeSolver solver(adult_map(), IlmConfig{});
  for (auto& f : frames) {
    const SolveResult plain = [&] {
      auto copy = f.observations;
      for (auto& o : copy) o.covariance.setZero();
      return solver.solve(copy, f.truth);
    }();
    for (auto& o : f.observations) o.covariance << 0.0, 0.1, 0.1, 0.0;  // off-diagonal only
    const SolveResult odd = solver.solve(f.observations, f.truth);
    EXPECT_EQ(odd.pose.x, plain.pose.x);
    EXPECT_EQ(odd.pose.theta, plain.pose.theta);
  }
}

TEST(CovarianceWeights, NonFiniteCovarianceIsInvalidInput) {
  auto frames = camera_like_frames(1);
  frames[0].observations[0].covariance(0, 0) = std::nan("");
  IterativeSolver solver(adult_map(), IlmConfig{});
  EXPECT_EQ(solver.solve(frames[0].observations, frames[0].truth).status, SolveStatus::InvalidInput);
}

}  // namespace
}  // namespace ilm
