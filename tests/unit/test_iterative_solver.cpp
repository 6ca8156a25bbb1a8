// ILM (paper, Algorithm 1) and the ICP baseline: exactness, iteration semantics, robustness to
// misclassification, outliers and bad input.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "ilm/core/estimation/iterative_solver.hpp"
#include "ilm/sim/camera.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

using test::adult_map;

sim::DetectionNoise noiseless() {
  sim::DetectionNoise n;
  n.position_noise = 0.0;
  return n;
}

/// A random pose inside the field from which the camera sees at least `min_visible` landmarks.
Pose2 pose_seeing(std::mt19937& rng, int min_visible, std::vector<sim::SimDetection>& frame) {
  std::uniform_real_distribution<double> ux(-6.5, 6.5), uy(-4.0, 4.0), ut(-M_PI, M_PI);
  for (;;) {
    const Pose2 p{ux(rng), uy(rng), ut(rng)};
    frame = sim::observe(adult_map(), p, {}, noiseless(), rng);
    if (static_cast<int>(frame.size()) >= min_visible) return p;
  }
}

struct SolverCase {
  const char* name;
  MatchingMode matching;
  PoseEstimator estimator;
  AssignmentMethod assignment;
};

class NoiselessFrames : public ::testing::TestWithParam<SolverCase> {};

IterativeSolver solver_for(const SolverCase& c) {
  IlmConfig config;
  config.matching = c.matching;
  config.estimator = c.estimator;
  config.assignment = c.assignment;
  return IterativeSolver(adult_map(), config);
}

// At the true pose the true matching costs zero, so it is the optimum: exact, every frame.
TEST_P(NoiselessFrames, ExactFromTheTruePose) {
  IterativeSolver solver = solver_for(GetParam());
  std::mt19937 rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<sim::SimDetection> frame;
    const Pose2 truth = pose_seeing(rng, 3, frame);
    const SolveResult r = solver.solve(sim::observations_of(frame), truth);
    ASSERT_EQ(r.status, SolveStatus::Ok) << "trial " << trial;
    EXPECT_POSE_NEAR(r.pose, truth, 1e-9, 1e-9);
    EXPECT_NEAR(r.mean_error, 0.0, 1e-9);
    ASSERT_EQ(r.matches.size(), frame.size());
    for (const Match& m : r.matches) EXPECT_EQ(m.landmark, frame[m.observation].true_landmark);
  }
}

// From a guess off by up to 0.4 m and 0.15 rad, iteration finds the exact pose on nearly every
// frame with five or more landmarks (a 3-landmark frame can have a second consistent matching).
TEST_P(NoiselessFrames, ExactFromANearbyGuess) {
  IterativeSolver solver = solver_for(GetParam());
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> offset(-0.4, 0.4), turn(-0.15, 0.15);
  int exact = 0;
  const int trials = 300;
  for (int trial = 0; trial < trials; ++trial) {
    std::vector<sim::SimDetection> frame;
    const Pose2 truth = pose_seeing(rng, 5, frame);
    const Pose2 guess{truth.x + offset(rng), truth.y + offset(rng), wrap_angle(truth.theta + turn(rng))};
    const SolveResult r = solver.solve(sim::observations_of(frame), guess);
    exact +=
        r.ok() && position_distance(r.pose, truth) < 1e-9 && heading_distance(r.pose, truth) < 1e-9 ? 1 : 0;
  }
  EXPECT_GE(exact, trials * 97 / 100);
}

INSTANTIATE_TEST_SUITE_P(
    Variants, NoiselessFrames,
    ::testing::Values(SolverCase{"BothKabschJv", MatchingMode::Both, PoseEstimator::Kabsch,
                                 AssignmentMethod::JonkerVolgenantCrouse},
                      SolverCase{"SeparateDltJv", MatchingMode::Separate, PoseEstimator::Dlt,
                                 AssignmentMethod::JonkerVolgenantCrouse},
                      SolverCase{"IdenticalKabschHungarian", MatchingMode::Identical, PoseEstimator::Kabsch,
                                 AssignmentMethod::Hungarian}),
    [](const auto& test_info) { return std::string(test_info.param.name); });

TEST(IterativeSolver, MaxIterationsOneIsASingleMatchAndEstimateStep) {
  IlmConfig config;
  config.max_iterations = 1;
  IterativeSolver solver(adult_map(), config);
  std::mt19937 rng(3);
  std::vector<sim::SimDetection> frame;
  const Pose2 truth = pose_seeing(rng, 5, frame);
  const SolveResult r =
      solver.solve(sim::observations_of(frame), {truth.x + 0.3, truth.y - 0.2, truth.theta});
  EXPECT_EQ(r.iterations, 1);
}

TEST(IterativeSolver, StopsWhenTheMatchingNoLongerChanges) {
  IlmConfig config;
  config.max_iterations = 50;
  IterativeSolver solver(adult_map(), config);
  std::mt19937 rng(4);
  std::vector<sim::SimDetection> frame;
  const Pose2 truth = pose_seeing(rng, 5, frame);
  const SolveResult r = solver.solve(sim::observations_of(frame), {truth.x + 0.3, truth.y, truth.theta});
  EXPECT_EQ(r.status, SolveStatus::Ok);
  EXPECT_LT(r.iterations, 5);  // converged long before the cap
}

// Paper, "ILM vs ICP": from a poor guess, one-to-one matching converges more often than nearest
// neighbour, because ICP lets several observations take the same landmark. Measured here with
// typed matching on both sides (ilm-convergence gives the rates per offset: docs/accuracy.md).
class IlmAgainstIcp : public ::testing::TestWithParam<double> {};

TEST_P(IlmAgainstIcp, ConvergesFromMoreGuesses) {
  IlmConfig ilm_config;
  ilm_config.max_iterations = 8;
  ilm_config.outliers.enabled = false;
  ilm_config.matching = MatchingMode::Separate;
  IlmConfig icp_config = ilm_config;
  icp_config.association = Association::NearestNeighbour;
  IterativeSolver ilm(adult_map(), ilm_config), icp(adult_map(), icp_config);
  std::mt19937 rng(5);
  const double max_offset = GetParam();
  std::uniform_real_distribution<double> offset(-max_offset, max_offset), turn(-0.5, 0.5);
  int ilm_correct = 0, icp_correct = 0;
  const int trials = 600;
  for (int trial = 0; trial < trials; ++trial) {
    std::vector<sim::SimDetection> frame;
    const Pose2 truth = pose_seeing(rng, 4, frame);
    const Pose2 guess{truth.x + offset(rng), truth.y + offset(rng), wrap_angle(truth.theta + turn(rng))};
    const auto observations = sim::observations_of(frame);
    ilm_correct += position_distance(ilm.solve(observations, guess).pose, truth) < 1e-6 ? 1 : 0;
    icp_correct += position_distance(icp.solve(observations, guess).pose, truth) < 1e-6 ? 1 : 0;
  }
  EXPECT_GT(ilm_correct, icp_correct + trials / 50) << "ILM " << ilm_correct << " vs ICP " << icp_correct;
}

INSTANTIATE_TEST_SUITE_P(GuessOffsets, IlmAgainstIcp, ::testing::Values(1.0, 2.0, 3.0),
                         [](const auto& test_info) {
                           return "PlusMinus" + std::to_string(int(test_info.param)) + "m";
                         });

// Paper, "Data Association": a misclassified landmark ruins separate matching; matching both ways
// and keeping the lower error recovers.
TEST(IterativeSolver, BothMatchingSurvivesAMisclassifiedLandmark) {
  IlmConfig config;
  config.outliers.enabled = false;
  IterativeSolver solver(adult_map(), config);
  std::mt19937 rng(6);
  int recovered = 0, trials = 0;
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<sim::SimDetection> frame;
    const Pose2 truth = pose_seeing(rng, 5, frame);
    auto observations = sim::observations_of(frame);
    observations[0].type = observations[0].type == LandmarkType::L ? LandmarkType::T : LandmarkType::L;
    const SolveResult r = solver.solve(observations, {truth.x + 0.2, truth.y + 0.2, truth.theta});
    ++trials;
    recovered += r.ok() && position_distance(r.pose, truth) < 1e-6 ? 1 : 0;
  }
  EXPECT_GE(recovered, trials * 9 / 10);
}

// Paper, "Outlier Dropping": false detections raise the error; RANSAC removes them.
TEST(IterativeSolver, RansacDropsFalseDetections) {
  IterativeSolver solver(adult_map(), IlmConfig{});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> far(3.0, 6.0), side(-3.0, 3.0);
  int exact = 0, dropped = 0;
  const int trials = 100;
  for (int trial = 0; trial < trials; ++trial) {
    std::vector<sim::SimDetection> frame;
    const Pose2 truth = pose_seeing(rng, 7, frame);
    auto observations = sim::observations_of(frame);
    for (int k = 0; k < 2; ++k) observations.push_back({LandmarkType::X, {far(rng), side(rng)}, 1.0});
    const SolveResult r = solver.solve(observations, {truth.x + 0.1, truth.y, truth.theta});
    ASSERT_EQ(r.status, SolveStatus::Ok) << "trial " << trial;
    EXPECT_POSE_NEAR(r.pose, truth, 0.6, 0.2);
    dropped += r.outliers_dropped ? 1 : 0;
    // Exact unless a false detection happens to lie near a landmark (then it is a plausible detection).
    exact += position_distance(r.pose, truth) < 1e-9 ? 1 : 0;
  }
  EXPECT_GE(dropped, trials * 9 / 10);
  EXPECT_GE(exact, trials * 9 / 10);
}

TEST(IterativeSolver, GatingLeavesAFarFalseDetectionUnmatched) {
  IlmConfig config;
  config.max_match_distance = 1.0;
  config.outliers.enabled = false;
  IterativeSolver solver(adult_map(), config);
  std::mt19937 rng(8);
  std::vector<sim::SimDetection> frame;
  const Pose2 truth = pose_seeing(rng, 5, frame);
  auto observations = sim::observations_of(frame);
  // A detection 2.5 m from every landmark: put it where the world has nothing.
  Eigen::Vector2d empty_world(0.0, 3.0);
  observations.push_back({LandmarkType::L, truth.inverse_transform(empty_world), 1.0});
  const SolveResult r = solver.solve(observations, truth);
  ASSERT_EQ(r.status, SolveStatus::Ok);
  EXPECT_POSE_NEAR(r.pose, truth, 1e-9, 1e-9);
  for (const Match& m : r.matches) EXPECT_NE(m.observation, static_cast<int>(observations.size()) - 1);
}

TEST(IterativeSolver, DuplicatedDetectionsAreMerged) {
  IterativeSolver solver(adult_map(), IlmConfig{});
  std::mt19937 rng(9);
  std::vector<sim::SimDetection> frame;
  const Pose2 truth = pose_seeing(rng, 4, frame);
  auto observations = sim::observations_of(frame);
  const auto copy = observations;
  observations.insert(observations.end(), copy.begin(), copy.end());
  const SolveResult r = solver.solve(observations, truth);
  ASSERT_EQ(r.status, SolveStatus::Ok);
  EXPECT_EQ(r.duplicates_merged, static_cast<int>(copy.size()));
  EXPECT_POSE_NEAR(r.pose, truth, 1e-9, 1e-9);
}

// A merged duplicate keeps the more confident detection, under that detection's own index; the
// matches stay in the caller's order even when the kept copies came in another order.
TEST(IterativeSolver, MergedDuplicatesKeepTheConfidentCopyInCallerOrder) {
  IterativeSolver solver(adult_map(), IlmConfig{});
  std::mt19937 rng(10);
  std::vector<sim::SimDetection> frame;
  const Pose2 truth = pose_seeing(rng, 5, frame);
  auto observations = sim::observations_of(frame);
  const int n = static_cast<int>(observations.size());
  for (Observation& o : observations) o.confidence = 0.5;
  // The confident copies, 1 cm off, in reverse order: copy of k at index 2n-1-k.
  for (int k = n - 1; k >= 0; --k) {
    Observation copy = observations[k];
    copy.p_body.x() += 0.01;
    copy.confidence = 1.0;
    observations.push_back(copy);
  }
  const SolveResult r = solver.solve(observations, truth);
  ASSERT_EQ(r.status, SolveStatus::Ok);
  EXPECT_EQ(r.duplicates_merged, n);
  ASSERT_EQ(static_cast<int>(r.matches.size()), n);
  for (int k = 0; k < n; ++k) {
    EXPECT_GE(r.matches[k].observation, n) << "match " << k << " kept the less confident copy";
    if (k > 0) {
      EXPECT_LT(r.matches[k - 1].observation, r.matches[k].observation) << "match " << k;
    }
  }
}

// Algorithm 1 stops when the matching repeats; the solver may tell that from the observations
// being plainly nearest their landmarks, without associating again. Either way its answer must be
// a fixed point: solving again from the answer's pose matches the same way in one step. Noisy,
// misclassified and false detections, guesses up to 1.2 m off, gated and ungated, assignment and
// nearest neighbour, typed and type-agnostic matching (outlier dropping off: it re-matches).
TEST(IterativeSolver, TheAnswerIsAFixedPointOfMatching) {
  struct Variant {
    MatchingMode matching;
    Association association;
    double gate;
  };
  const Variant variants[] = {
      {MatchingMode::Separate, Association::OptimalAssignment, 0.0},
      {MatchingMode::Separate, Association::OptimalAssignment, 0.8},
      {MatchingMode::Identical, Association::OptimalAssignment, 0.0},
      {MatchingMode::Identical, Association::OptimalAssignment, 0.8},
      {MatchingMode::Separate, Association::NearestNeighbour, 0.0},
      {MatchingMode::Identical, Association::NearestNeighbour, 0.8},
  };
  sim::DetectionNoise noise;
  noise.misclassification_rate = 0.1;
  noise.false_positive_rate = 0.1;
  sim::CameraModel camera;
  camera.max_range = 8.0;
  for (const Variant& v : variants) {
    IlmConfig config;
    config.matching = v.matching;
    config.association = v.association;
    config.max_match_distance = v.gate;
    config.outliers.enabled = false;
    config.max_iterations = 50;
    IterativeSolver solver(adult_map(), config);
    std::mt19937 rng(21);
    std::uniform_real_distribution<double> ux(-6.5, 6.5), uy(-4.0, 4.0), ut(-M_PI, M_PI), off(0.0, 1.2);
    int checked = 0;
    for (int trial = 0; trial < 400; ++trial) {
      const Pose2 truth{ux(rng), uy(rng), ut(rng)};
      const auto observations = sim::observations_of(sim::observe(adult_map(), truth, camera, noise, rng));
      const double a = ut(rng), d = off(rng);
      const Pose2 guess{truth.x + d * std::cos(a), truth.y + d * std::sin(a),
                        truth.theta + 0.3 * (off(rng) - 0.6)};
      const SolveResult first = solver.solve(observations, guess);
      if ((first.status != SolveStatus::Ok && first.status != SolveStatus::HighError) ||
          first.iterations == config.max_iterations)
        continue;
      const SolveResult again = solver.solve(observations, first.pose);
      ASSERT_EQ(again.matches.size(), first.matches.size())
          << "variant " << &v - variants << " trial " << trial;
      for (std::size_t k = 0; k < first.matches.size(); ++k) {
        EXPECT_EQ(again.matches[k].observation, first.matches[k].observation);
        EXPECT_EQ(again.matches[k].landmark, first.matches[k].landmark)
            << "variant " << &v - variants << " trial " << trial;
      }
      EXPECT_EQ(again.iterations, 1);
      EXPECT_POSE_NEAR(again.pose, first.pose, 1e-9, 1e-9);
      ++checked;
    }
    EXPECT_GT(checked, 250) << "variant " << &v - variants;
  }
}

TEST(IterativeSolver, CovarianceIsSymmetricPositiveDefinite) {
  IterativeSolver solver(adult_map(), IlmConfig{});
  std::mt19937 rng(10);
  sim::DetectionNoise noise;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<sim::SimDetection> frame;
    const Pose2 truth = pose_seeing(rng, 5, frame);
    frame = sim::observe(adult_map(), truth, {}, noise, rng);
    const SolveResult r = solver.solve(sim::observations_of(frame), truth);
    if (!r.ok()) continue;
    EXPECT_TRUE(r.covariance.isApprox(r.covariance.transpose()));
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(r.covariance).eigenvalues().minCoeff(), 0.0);
  }
}

}  // namespace
}  // namespace ilm
