// Speed of one localization frame (paper, "Iterative Landmark Matching": 0.901 ms with DLT and
// 1.132 ms with Kabsch for ILM with at most 4 iterations on an i7 laptop; target here <= 10 us).
// Frames: AdultSize map, 8-12 visible landmarks with the paper's +-0.5 m noise, prior 0.5 m off.
#include <benchmark/benchmark.h>

#include <random>

#include "bench_frames.hpp"
#include "ilm/core/estimation/iterative_solver.hpp"
#include "ilm/core/estimation/pose_estimation.hpp"

namespace ilm {
namespace {

using bench::adult_map;
using bench::BenchFrame;
using bench::frames;

void run_solver(benchmark::State& state, IlmConfig config) {
  IterativeSolver solver(adult_map(), config);
  SolveResult result;
  result.matches.reserve(64);
  std::size_t i = 0;
  long ok = 0;
  for (auto _ : state) {
    const BenchFrame& f = frames()[i++ % frames().size()];
    solver.solve(f.observations.data(), static_cast<int>(f.observations.size()), f.guess, result);
    benchmark::DoNotOptimize(result.pose);
    ok += result.ok() ? 1 : 0;
  }
  state.counters["ok_fraction"] =
      benchmark::Counter(static_cast<double>(ok), benchmark::Counter::kAvgIterations);
}

void BM_IlmFrame_Kabsch(benchmark::State& state) {
  IlmConfig c;
  c.max_iterations = 4;
  run_solver(state, c);
}
void BM_IlmFrame_Dlt(benchmark::State& state) {
  IlmConfig c;
  c.max_iterations = 4;
  c.estimator = PoseEstimator::Dlt;
  run_solver(state, c);
}
void BM_IlmFrame_SeparateOnly(benchmark::State& state) {
  IlmConfig c;
  c.matching = MatchingMode::Separate;
  run_solver(state, c);
}
void BM_IcpFrame(benchmark::State& state) {
  IlmConfig c;
  c.association = Association::NearestNeighbour;
  run_solver(state, c);
}

void run_estimator(benchmark::State& state, PoseEstimator method) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5.0, 5.0), noise(-0.5, 0.5);
  const Pose2 pose{1.0, -2.0, 0.7};
  std::vector<Eigen::Vector2d> body(10), world(10);
  for (int i = 0; i < 10; ++i) {
    body[i] = {u(rng), u(rng)};
    world[i] = pose.transform(body[i]) + Eigen::Vector2d(noise(rng), noise(rng));
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(body.data());
    const PoseFit fit = estimate_pose(method, body.data(), world.data(), nullptr, 10);
    benchmark::DoNotOptimize(fit);
  }
}
void BM_Kabsch_10Pairs(benchmark::State& state) {
  run_estimator(state, PoseEstimator::Kabsch);
}
void BM_Dlt_10Pairs(benchmark::State& state) {
  run_estimator(state, PoseEstimator::Dlt);
}

BENCHMARK(BM_IlmFrame_Kabsch);
BENCHMARK(BM_IlmFrame_Dlt);
BENCHMARK(BM_IlmFrame_SeparateOnly);
BENCHMARK(BM_IcpFrame);
BENCHMARK(BM_Kabsch_10Pairs);
BENCHMARK(BM_Dlt_10Pairs);

}  // namespace
}  // namespace ilm
