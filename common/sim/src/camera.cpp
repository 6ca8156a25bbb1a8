#include "ilm/sim/camera.hpp"

#include <algorithm>
#include <cmath>

namespace ilm::sim {

bool is_visible(const CameraModel& camera, const Pose2& T_world_body, const Eigen::Vector2d& p_world) {
  const Eigen::Vector2d p_body = T_world_body.inverse_transform(p_world);
  const double range = p_body.norm();
  if (range < camera.min_range || range > camera.max_range) return false;
  return std::abs(std::atan2(p_body.y(), p_body.x())) <= camera.fov_rad / 2.0;
}

std::vector<SimDetection> observe(const FieldMap& map, const Pose2& T_world_body, const CameraModel& camera,
                                  const DetectionNoise& noise, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> jitter(-noise.position_noise, noise.position_noise);
  std::uniform_int_distribution<int> any_type(0, kLandmarkTypeCount - 1);
  std::uniform_int_distribution<int> other_type(0, kLandmarkTypeCount - 2);  // one of the three others
  std::vector<SimDetection> frame;
  for (const Landmark& l : map.landmarks()) {
    if (!is_visible(camera, T_world_body, l.p_world)) continue;
    // Draw every random number for every visible landmark, so that changing one rate does not
    // shift the noise of the others.
    const double miss_draw = unit(rng), class_draw = unit(rng);
    const int wrong_type = other_type(rng);
    const Eigen::Vector2d offset(jitter(rng), jitter(rng));
    if (miss_draw < noise.miss_rate) continue;
    SimDetection d;
    d.true_landmark = l.id;
    d.observation.p_body = T_world_body.inverse_transform(l.p_world) + offset;
    d.observation.type = l.type;
    if (class_draw < noise.misclassification_rate)
      d.observation.type =
          static_cast<LandmarkType>(wrong_type >= static_cast<int>(l.type) ? wrong_type + 1 : wrong_type);
    d.observation.confidence = 1.0;
    frame.push_back(d);
  }
  if (noise.false_positive_rate > 0.0) {
    std::poisson_distribution<int> spurious_count(noise.false_positive_rate);
    const int n = spurious_count(rng);
    std::uniform_real_distribution<double> range(camera.min_range, camera.max_range);
    std::uniform_real_distribution<double> bearing(-camera.fov_rad / 2.0, camera.fov_rad / 2.0);
    for (int k = 0; k < n; ++k) {
      SimDetection d;
      const double r = range(rng), b = bearing(rng);
      d.observation.p_body = {r * std::cos(b), r * std::sin(b)};
      d.observation.type = static_cast<LandmarkType>(any_type(rng));
      d.observation.confidence = 1.0;
      frame.push_back(d);
    }
  }
  // A detector reports in no particular map order.
  std::shuffle(frame.begin(), frame.end(), rng);
  return frame;
}

std::vector<Observation> observations_of(const std::vector<SimDetection>& detections) {
  std::vector<Observation> out;
  out.reserve(detections.size());
  for (const auto& d : detections) out.push_back(d.observation);
  return out;
}

}  // namespace ilm::sim
