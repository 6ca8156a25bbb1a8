// Speed of the two fusion filters behind PoseFusion (paper, "Filtering"): ParticleFusion with 200
// particles beside EkfFusion (the EKF), both with a full 2 s history (odometry at 100 Hz and an
// estimate every 50 ms before timing starts). Cases: one odometry sample (motion update of every
// particle, history bookkeeping), one estimate stamped at the newest odometry (gate, weights,
// resampling when due) and one estimate 100 ms late (the same plus the replay of 10 odometry
// samples). Timed with a manual clock around the one call, so the odometry that keeps the stream
// going between estimates is not counted.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "ilm/core/fusion/pose_fusion_factory.hpp"

namespace ilm {
namespace {

const Eigen::Matrix3d kR = Eigen::Vector3d(0.02, 0.02, 0.005).asDiagonal();
const Odometry kWalk{0.5, 0.05, 0.3};

/// The true pose of the circle walked with kWalk, at t.
Pose2 truth_at(double t) {
  const double radius = kWalk.v_forward / kWalk.yaw_rate, a = kWalk.yaw_rate * t;
  return {radius * std::sin(a), radius * (1.0 - std::cos(a)), wrap_angle(a)};
}

struct Stream {
  std::unique_ptr<PoseFusion> fusion;
  int k = 0;  ///< odometry samples fed
  double t() const { return 0.01 * k; }
  void odometry() { fusion->add_odometry(0.01 * k++, kWalk); }
};

Stream warmed_up(FusionFilter filter) {
  PoseFusionConfig config;
  config.filter = filter;
  Stream s{make_pose_fusion(config)};
  s.fusion->add_estimate(0.0, truth_at(0.0), kR);
  while (s.k < 300) {
    s.odometry();
    if (s.k % 5 == 0) s.fusion->add_estimate(s.t() - 0.06, truth_at(s.t() - 0.06), kR);
  }
  return s;
}

double seconds_of(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void BM_FusionOdometry(benchmark::State& state, FusionFilter filter) {
  Stream s = warmed_up(filter);
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    s.odometry();
    state.SetIterationTime(seconds_of(start));
    if (s.k % 5 == 0) s.fusion->add_estimate(s.t() - 0.06, truth_at(s.t() - 0.06), kR);
  }
  benchmark::DoNotOptimize(s.fusion->pose());
}

void BM_FusionEstimate(benchmark::State& state, FusionFilter filter, double delay) {
  Stream s = warmed_up(filter);
  for (auto _ : state) {
    for (int i = 0; i < 5; ++i) s.odometry();  // 20 Hz estimates between 100 Hz odometry
    const double stamp = 0.01 * (s.k - 1) - delay;
    const Pose2 z = truth_at(stamp);
    const auto start = std::chrono::steady_clock::now();
    const FusionOutcome outcome = s.fusion->add_estimate(stamp, z, kR);
    state.SetIterationTime(seconds_of(start));
    benchmark::DoNotOptimize(outcome);
  }
}

BENCHMARK_CAPTURE(BM_FusionOdometry, ekf, FusionFilter::Ekf)->UseManualTime();
BENCHMARK_CAPTURE(BM_FusionOdometry, particle_200, FusionFilter::Particle)->UseManualTime();
BENCHMARK_CAPTURE(BM_FusionEstimate, ekf_in_time, FusionFilter::Ekf, 0.0)->UseManualTime();
BENCHMARK_CAPTURE(BM_FusionEstimate, particle_200_in_time, FusionFilter::Particle, 0.0)->UseManualTime();
BENCHMARK_CAPTURE(BM_FusionEstimate, ekf_100ms_late, FusionFilter::Ekf, 0.1)->UseManualTime();
BENCHMARK_CAPTURE(BM_FusionEstimate, particle_200_100ms_late, FusionFilter::Particle, 0.1)->UseManualTime();

}  // namespace
}  // namespace ilm
