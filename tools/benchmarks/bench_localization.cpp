// Speed of one localization frame (paper, "Iterative Landmark Matching": 0.901 ms with DLT and
// 1.132 ms with Kabsch for ILM with at most 4 iterations on an i7 laptop; target here <= 10 us).
// Frames: AdultSize map, 8-12 visible landmarks with the paper's +-0.5 m noise, prior 0.5 m off.
#include <benchmark/benchmark.h>

#include <random>

#include "ilm/core/iterative_solver.hpp"
#include "ilm/core/pose_estimation.hpp"
#include "ilm/sim/camera.hpp"

namespace ilm {
namespace {

struct BenchFrame {
  std::vector<Observation> observations;
  Pose2 guess;
};

const FieldMap& adult_map() {
  static const FieldMap map = FieldMap::from_dimensions(FieldDimensions::adult_size());
  return map;
}

/// 256 frames with 8-12 visible landmarks (a 9 m camera range), guess 0.5 m off the truth.
const std::vector<BenchFrame>& frames() {
  static const std::vector<BenchFrame> cache = [] {
    std::vector<BenchFrame> out;
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> ux(-6.5, 6.5), uy(-4.0, 4.0), ut(-M_PI, M_PI), dir(-M_PI, M_PI);
    sim::CameraModel camera;
    camera.max_range = 9.0;
    while (out.size() < 256) {
      const Pose2 truth{ux(rng), uy(rng), ut(rng)};
      auto observations =
          sim::observations_of(sim::observe(adult_map(), truth, camera, sim::DetectionNoise{}, rng));
      if (observations.size() < 8 || observations.size() > 12) continue;
      const double a = dir(rng);
      out.push_back(
          {std::move(observations), {truth.x + 0.5 * std::cos(a), truth.y + 0.5 * std::sin(a), truth.theta}});
    }
    return out;
  }();
  return cache;
}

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
