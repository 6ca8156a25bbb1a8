// Speed of the aMCL baseline against ILM (paper, "Field Test": aMCL with 200 particles took 11.4 ms,
// about ten times ILM; the product's target is ILM at least 50x faster than one aMCL update;
// docs/performance.md).
// Frames: the ones bench_localization.cpp times ILM on (AdultSize map, 8-12 visible landmarks with
// the paper's +-0.5 m noise, seed 42), each with its own particle cloud around the guess 0.5 m off.
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <random>

#include "bench_frames.hpp"
#include "ilm/core/amcl/amcl.hpp"
#include "ilm/core/estimation/iterative_solver.hpp"

namespace ilm {
namespace {

using bench::adult_map;
using bench::BenchFrame;
using bench::frames;

/// One filter per frame, its particles (200 unless `config` says otherwise) spread around the
/// frame's guess (0.3 m, 0.2 rad).
std::vector<std::unique_ptr<Amcl>> make_filters(const AmclConfig& config = {}) {
  std::vector<std::unique_ptr<Amcl>> filters;
  for (const BenchFrame& f : frames()) {
    filters.push_back(std::make_unique<Amcl>(adult_map(), config));
    filters.back()->initialize_around(f.guess);
  }
  return filters;
}

/// One measurement update: typed association and likelihood for 200 particles, w_slow / w_fast,
/// resampling when due, and the cluster estimate.
void BM_AmclUpdate_200(benchmark::State& state) {
  auto filters = make_filters();
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % frames().size();
    const AmclEstimate& e = filters[k]->measurement_update(static_cast<double>(i), frames()[k].observations);
    benchmark::DoNotOptimize(e.pose);
  }
}

/// One odometry sample's motion update (200 particles, 10 ms, walking and turning).
void BM_AmclMotion_200(benchmark::State& state) {
  Amcl amcl(adult_map());
  amcl.initialize_around({0.0, 0.0, 0.0});
  for (auto _ : state) {
    amcl.motion_update({0.5, 0.1, 0.3}, 0.01);
    benchmark::DoNotOptimize(amcl.particles().data());
  }
}

/// Seconds spent in each, summed over the run.
struct SideBySide {
  double ilm_seconds = 0.0, amcl_seconds = 0.0;
};

/// What the aMCL side of a side-by-side iteration does with its frame.
enum class AmclStep {
  Measurement,  // measurement_update only: likelihoods, w_slow / w_fast, resampling when due, estimate
  Full,         // one whole update (Table 8.3): the motion step of a 30 Hz frame, then the above
};

/// Each iteration solves one frame with ILM, then updates that frame's aMCL filter with the same
/// observations, each timed on its own. With AmclStep::Full the update first moves the particles
/// by one camera frame (1/30 s) of a robot walking 0.3 m/s and turning 0.3 rad/s, forward on one
/// visit of the frame and back on the next, so that the cloud stays on the frame's pose.
SideBySide run_side_by_side(benchmark::State& state, const AmclConfig& amcl_config,
                            AmclStep step = AmclStep::Measurement) {
  constexpr double kFramePeriod = 1.0 / 30.0;  // [s]
  const Odometry forward{0.3, 0.0, 0.3}, back{-0.3, 0.0, -0.3};
  IlmConfig ilm_config;
  ilm_config.max_iterations = 4;  // as BM_IlmFrame_Kabsch
  IterativeSolver solver(adult_map(), ilm_config);
  SolveResult result;
  result.matches.reserve(64);
  auto filters = make_filters(amcl_config);
  using Clock = std::chrono::steady_clock;
  SideBySide time;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % frames().size();
    const BenchFrame& f = frames()[k];
    const auto t0 = Clock::now();
    solver.solve(f.observations.data(), static_cast<int>(f.observations.size()), f.guess, result);
    benchmark::DoNotOptimize(result.pose);
    const auto t1 = Clock::now();
    if (step == AmclStep::Full)
      filters[k]->motion_update((i / frames().size()) % 2 == 0 ? forward : back, kFramePeriod);
    const AmclEstimate& e = filters[k]->measurement_update(static_cast<double>(i), f.observations);
    benchmark::DoNotOptimize(e.pose);
    const auto t2 = Clock::now();
    time.ilm_seconds += std::chrono::duration<double>(t1 - t0).count();
    time.amcl_seconds += std::chrono::duration<double>(t2 - t1).count();
  }
  return time;
}

/// Counters of a side-by-side run: ilm_us, amcl_us (per frame, averaged over the run) and
/// ilm_speedup = amcl_us / ilm_us.
void report_ratio(benchmark::State& state, const SideBySide& time) {
  const double n = static_cast<double>(state.iterations());
  state.counters["ilm_us"] = 1e6 * time.ilm_seconds / n;
  state.counters["amcl_us"] = 1e6 * time.amcl_seconds / n;
  state.counters["ilm_speedup"] = time.ilm_seconds > 0.0 ? time.amcl_seconds / time.ilm_seconds : 0.0;
}

/// ILM frame time over aMCL measurement update time on the same frames, timed side by side in
/// one loop.
void BM_IlmVsAmcl_Ratio(benchmark::State& state) {
  report_ratio(state, run_side_by_side(state, AmclConfig{}));
}

/// The same against one whole aMCL update, as Probabilistic Robotics' Table 8.3 makes it per time
/// step and as ilm-amcl makes it (at the least) per camera frame: the motion step (line 4) before
/// the measurement update. ILM needs no motion step of its own: its guess is the fused state,
/// which the fusion filter predicts in either pipeline.
void BM_IlmVsAmcl_FullUpdate(benchmark::State& state) {
  report_ratio(state, run_side_by_side(state, AmclConfig{}, AmclStep::Full));
}

/// Why ILM is slower in BM_IlmVsAmcl_Ratio than alone: the same loop with `particles` per aMCL
/// filter, counter ilm_us. The ILM frame's time grows with the aMCL update it follows.
void BM_IlmAfterAmcl(benchmark::State& state) {
  AmclConfig amcl_config;
  amcl_config.particles = static_cast<int>(state.range(0));
  const SideBySide time = run_side_by_side(state, amcl_config);
  state.counters["ilm_us"] = 1e6 * time.ilm_seconds / static_cast<double>(state.iterations());
}

BENCHMARK(BM_AmclUpdate_200);
BENCHMARK(BM_AmclMotion_200);
BENCHMARK(BM_IlmVsAmcl_Ratio);
BENCHMARK(BM_IlmVsAmcl_FullUpdate);
BENCHMARK(BM_IlmAfterAmcl)->ArgName("particles")->Arg(1)->Arg(20)->Arg(200);

}  // namespace
}  // namespace ilm
