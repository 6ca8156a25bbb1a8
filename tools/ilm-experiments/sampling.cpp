#include "sampling.hpp"

#include <numeric>

#include "ilm/core/evaluation/run_statistics.hpp"

namespace ilm::experiments {

Pose2 random_field_pose(const FieldDimensions& field, std::mt19937& rng) {
  std::uniform_real_distribution<double> ux(-field.field_length / 2.0, field.field_length / 2.0);
  std::uniform_real_distribution<double> uy(-field.field_width / 2.0, field.field_width / 2.0);
  std::uniform_real_distribution<double> ut(-M_PI, M_PI);
  const double x = ux(rng), y = uy(rng);
  return {x, y, ut(rng)};
}

TruthFrame frame_at(const FieldMap& map, const Pose2& truth, const sim::DetectionNoise& noise,
                    std::mt19937& rng) {
  TruthFrame frame;
  frame.truth = truth;
  frame.detections = sim::observe(map, truth, sim::CameraModel{}, noise, rng);
  frame.observations = sim::observations_of(frame.detections);
  return frame;
}

TruthFrame random_frame(const FieldMap& map, const sim::DetectionNoise& noise, int min_landmarks,
                        std::mt19937& rng) {
  for (;;) {
    TruthFrame frame = frame_at(map, random_field_pose(map.dimensions(), rng), noise, rng);
    if (static_cast<int>(frame.observations.size()) >= min_landmarks) return frame;
  }
}

sim::DetectionNoise noiseless() {
  sim::DetectionNoise noise;
  noise.position_noise = 0.0;
  return noise;
}

bool matching_correct(const SolveResult& result, const TruthFrame& frame) {
  if (!result.ok() || result.matches.size() != frame.detections.size()) return false;
  for (const Match& m : result.matches) {
    if (m.observation < 0 || m.observation >= static_cast<int>(frame.detections.size())) return false;
    if (m.landmark != frame.detections[static_cast<std::size_t>(m.observation)].true_landmark) return false;
  }
  return true;
}

TimeSummary summarize_ms(const std::vector<double>& milliseconds) {
  TimeSummary s;
  if (milliseconds.empty()) return s;
  s.mean = std::accumulate(milliseconds.begin(), milliseconds.end(), 0.0) /
           static_cast<double>(milliseconds.size());
  s.p50 = percentile(milliseconds, 0.5);
  s.p99 = percentile(milliseconds, 0.99);
  return s;
}

double fraction(const std::vector<char>& flags) {
  if (flags.empty()) return 0.0;
  const long hits = std::count(flags.begin(), flags.end(), 1);
  return static_cast<double>(hits) / static_cast<double>(flags.size());
}

}  // namespace ilm::experiments
