// "No heap allocation per frame in steady state": this executable replaces the global operator
// new, counts every allocation, and checks that solving frames (ILM, ICP, Hungarian, the outlier
// path, gating, the tracker's tracking path) allocates nothing once the first frame has warmed up
// the reused result.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "allocation_counter.hpp"
#include "ilm/core/estimation/iterative_solver.hpp"
#include "ilm/core/tracking/tracker.hpp"
#include "ilm/sim/camera.hpp"

namespace ilm {
namespace {

struct Frame {
  std::vector<Observation> observations;
  Pose2 guess;
};

/// Noisy frames with false positives (so RANSAC runs) prepared before counting starts.
std::vector<Frame> make_frames(const FieldMap& map, int count) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> ux(-6.0, 6.0), uy(-4.0, 4.0), ut(-M_PI, M_PI), off(-0.3, 0.3);
  sim::DetectionNoise noise;
  noise.false_positive_rate = 1.0;
  noise.misclassification_rate = 0.1;
  std::vector<Frame> frames;
  while (static_cast<int>(frames.size()) < count) {
    const Pose2 truth{ux(rng), uy(rng), ut(rng)};
    auto observations = sim::observations_of(sim::observe(map, truth, {}, noise, rng));
    frames.push_back({std::move(observations), {truth.x + off(rng), truth.y + off(rng), truth.theta}});
  }
  return frames;
}

long allocations_while_solving(const IlmConfig& config) {
  const FieldMap map = FieldMap::from_dimensions(FieldDimensions::adult_size());
  const std::vector<Frame> frames = make_frames(map, 500);
  IterativeSolver solver(map, config);
  SolveResult result;
  result.matches.reserve(static_cast<std::size_t>(config.max_observations));
  solver.solve(frames[0].observations.data(), static_cast<int>(frames[0].observations.size()),
               frames[0].guess, result);
  const long before = test::allocation_count.load();
  int outlier_frames = 0;
  for (const Frame& f : frames) {
    solver.solve(f.observations.data(), static_cast<int>(f.observations.size()), f.guess, result);
    outlier_frames += result.outliers_dropped ? 1 : 0;
  }
  const long after = test::allocation_count.load();
  EXPECT_GT(outlier_frames, 0) << "the frames should exercise the RANSAC path";
  return after - before;
}

TEST(NoAllocation, IlmWithOutlierDropping) {
  EXPECT_EQ(allocations_while_solving(IlmConfig{}), 0);
}

TEST(NoAllocation, IcpBaseline) {
  IlmConfig config;
  config.association = Association::NearestNeighbour;
  EXPECT_EQ(allocations_while_solving(config), 0);
}

TEST(NoAllocation, HungarianWithGatingAndDlt) {
  IlmConfig config;
  config.assignment = AssignmentMethod::Hungarian;
  config.max_match_distance = 1.0;
  config.estimator = PoseEstimator::Dlt;
  EXPECT_EQ(allocations_while_solving(config), 0);
}

TEST(NoAllocation, TrackerWhileTracking) {
  const FieldMap map = FieldMap::from_dimensions(FieldDimensions::adult_size());
  std::mt19937 rng(5);
  // A robot walking slowly along x: every frame is trackable from the previous pose.
  std::vector<std::vector<Observation>> frames;
  for (int k = 0; k < 300; ++k) {
    const Pose2 truth{-4.0 + 0.01 * k, -1.0, 0.3};
    frames.push_back(sim::observations_of(sim::observe(map, truth, {}, sim::DetectionNoise{}, rng)));
  }
  Tracker tracker(map, IlmConfig{}, TrackerConfig{});
  tracker.set_pose({-4.0, -1.0, 0.3}, 0.0);
  tracker.update(0.0, frames[0]);
  const long before = test::allocation_count.load();
  int accepted = 0;
  for (int k = 1; k < 300; ++k) accepted += tracker.update(0.05 * k, frames[k]).accepted ? 1 : 0;
  EXPECT_EQ(test::allocation_count.load() - before, 0);
  EXPECT_GT(accepted, 250);
  EXPECT_EQ(tracker.state(), TrackState::Tracking);
}

// The counter itself works (a test that could not fail would prove nothing).
TEST(NoAllocation, CounterSeesAllocations) {
  const long before = test::allocation_count.load();
  // A direct call (a new-expression whose result does not escape may be elided by the compiler).
  void* volatile block = ::operator new(64);
  ::operator delete(block);
  EXPECT_EQ(test::allocation_count.load() - before, 1);
  std::vector<int> grown;
  grown.resize(1000);
  volatile int sink = grown[999];
  (void)sink;
  EXPECT_GE(test::allocation_count.load() - before, 2) << "a growing vector allocates";
}

}  // namespace
}  // namespace ilm
