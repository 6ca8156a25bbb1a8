#pragma once
// The frames every localization benchmark times, so that ILM and aMCL are timed on the same ones:
// AdultSize map, 256 frames with 8-12 visible landmarks (a 9 m camera range) and the paper's
// +-0.5 m noise, each with a guess 0.5 m off the truth; seed 42.

#include <cmath>
#include <random>
#include <vector>

#include "ilm/core/model/field_map.hpp"
#include "ilm/core/model/landmark.hpp"
#include "ilm/sim/camera.hpp"

namespace ilm::bench {

struct BenchFrame {
  std::vector<Observation> observations;
  Pose2 guess;
};

inline const FieldMap& adult_map() {
  static const FieldMap map = FieldMap::from_dimensions(FieldDimensions::adult_size());
  return map;
}

inline const std::vector<BenchFrame>& frames() {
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

}  // namespace ilm::bench
