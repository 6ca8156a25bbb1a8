#pragma once
// What the experiments share: poses sampled uniformly on the field, the frames the paper's
// 110 degree camera sees from them (common/sim), the test for a correct matching, and timing.

#include <chrono>
#include <nlohmann/json.hpp>
#include <random>
#include <vector>

#include "ilm/core/estimation/solve_result.hpp"
#include "ilm/core/model/field_map.hpp"
#include "ilm/core/model/pose2.hpp"
#include "ilm/sim/camera.hpp"

namespace ilm::experiments {

/// A simulated frame and the pose it was seen from.
struct TruthFrame {
  Pose2 truth;                                ///< T_world_body
  std::vector<sim::SimDetection> detections;  ///< with the landmark each one came from
  std::vector<Observation> observations;      ///< what the solver gets
};

/// Uniform on the field (lines included), heading uniform in [-pi, pi).
Pose2 random_field_pose(const FieldDimensions& field, std::mt19937& rng);

/// The frame seen from `truth` with the default camera (110 degrees, 7 m) and `noise`.
TruthFrame frame_at(const FieldMap& map, const Pose2& truth, const sim::DetectionNoise& noise,
                    std::mt19937& rng);

/// Frames from uniform random poses, redrawn until at least `min_landmarks` are in view.
TruthFrame random_frame(const FieldMap& map, const sim::DetectionNoise& noise, int min_landmarks,
                        std::mt19937& rng);

/// Noiseless detections (the matching experiments separate association from noise).
sim::DetectionNoise noiseless();

/// The paper's definition of a correct matching ("ILM vs ICP"): the solve succeeded and every
/// detection of the frame is associated with the map landmark it was generated from (none left
/// unmatched, none on a wrong landmark).
bool matching_correct(const SolveResult& result, const TruthFrame& frame);

/// Mean, median and 99th percentile of a set of durations [ms].
struct TimeSummary {
  double mean = 0.0, p50 = 0.0, p99 = 0.0;
  nlohmann::json to_json() const { return {{"mean", mean}, {"p50", p50}, {"p99", p99}}; }
};
TimeSummary summarize_ms(const std::vector<double>& milliseconds);

/// Wall time of one call [ms] on the steady clock (its overhead, ~20 ns here, is far below the
/// microsecond calls it times).
template <class Call>
double time_ms(Call&& call) {
  const auto start = std::chrono::steady_clock::now();
  call();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

/// Fraction of true values (0 for none).
double fraction(const std::vector<char>& flags);

}  // namespace ilm::experiments
