// Speed of the perception adapter's projection (ilm/camera): one pixel -> ground point with its
// covariance, and a frame of 12 pixels (one cv::undistortPoints call), plumb-bob and fisheye.
// An AdultSize camera 1.1 m up, pitched 0.45 rad down and panned 0.3 rad; pixels spread over the
// lower two thirds of the image (where the field is).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "ilm/camera/ground_projection.hpp"

namespace ilm::camera {
namespace {

Intrinsics bench_camera(DistortionModel model) {
  Intrinsics c;
  c.model = model;
  c.distortion = model == DistortionModel::PlumbBob
                     ? std::array<double, 5>{-0.12, 0.05, 0.0012, -0.0008, -0.01}
                     : std::array<double, 5>{0.02, -0.01, 0.004, -0.001, 0.0};
  return c;
}

std::vector<Eigen::Vector2d> bench_pixels(const Intrinsics& c, int count) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, c.width - 1.0), v(c.height / 3.0, c.height - 1.0);
  std::vector<Eigen::Vector2d> out;
  for (int i = 0; i < count; ++i) out.emplace_back(u(rng), v(rng));
  return out;
}

ProjectionConfig bench_config() {
  ProjectionConfig config;
  config.pose_sigma = {0.005, 0.008, 0.005};
  return config;
}

const CameraPose kPose{0.05, 0.0, 1.1, 0.01, 0.45, 0.3};

void BM_CameraProjectPoint(benchmark::State& state, DistortionModel model) {
  const Intrinsics c = bench_camera(model);
  const GroundProjector projector(c, bench_config());
  const std::vector<Eigen::Vector2d> pixels = bench_pixels(c, 256);
  std::size_t i = 0;
  for (auto _ : state) {
    Projection p = projector.project(kPose, pixels[i++ % pixels.size()]);
    benchmark::DoNotOptimize(p);
  }
}

void BM_CameraProjectFrame(benchmark::State& state, DistortionModel model) {
  const Intrinsics c = bench_camera(model);
  const GroundProjector projector(c, bench_config());
  const std::vector<Eigen::Vector2d> pixels = bench_pixels(c, static_cast<int>(state.range(0)));
  std::vector<Projection> out;
  for (auto _ : state) {
    projector.project(kPose, pixels, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
}

BENCHMARK_CAPTURE(BM_CameraProjectPoint, plumb_bob, DistortionModel::PlumbBob);
BENCHMARK_CAPTURE(BM_CameraProjectPoint, equidistant, DistortionModel::Equidistant);
BENCHMARK_CAPTURE(BM_CameraProjectFrame, plumb_bob, DistortionModel::PlumbBob)->Arg(12);
BENCHMARK_CAPTURE(BM_CameraProjectFrame, equidistant, DistortionModel::Equidistant)->Arg(12);

}  // namespace
}  // namespace ilm::camera
