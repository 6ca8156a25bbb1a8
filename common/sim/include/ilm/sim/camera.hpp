#pragma once
// What a robot's camera reports from a pose: the landmarks inside its field of view and range,
// with the paper's noise model (paper, "Simulation": uniform +-0.5 m on landmark positions) and
// the detector's failure modes (misclassification, false positives, missed detections).

#include <random>
#include <vector>

#include "ilm/core/model/field_map.hpp"
#include "ilm/core/model/pose2.hpp"

namespace ilm::sim {

struct CameraModel {
  double fov_rad = 110.0 * M_PI / 180.0;  ///< horizontal field of view (ZED 2i in the paper)
  double max_range = 7.0;                 ///< [m] farther landmarks are not detected
  double min_range = 0.3;                 ///< [m] closer ones are below the image
};

struct DetectionNoise {
  double position_noise = 0.5;        ///< [m] uniform +-this on each body-frame coordinate
  double misclassification_rate = 0;  ///< probability a detection gets a wrong type
  double false_positive_rate = 0;     ///< expected spurious detections per frame (Poisson)
  double miss_rate = 0;               ///< probability a visible landmark is not reported
};

/// A simulated detection and the map landmark it came from (-1 for a false positive).
struct SimDetection {
  Observation observation;
  int true_landmark = -1;
};

/// True when the map point is inside the camera's view from T_world_body.
bool is_visible(const CameraModel& camera, const Pose2& T_world_body, const Eigen::Vector2d& p_world);

/// The frame the camera reports from T_world_body. Deterministic for a given generator state.
std::vector<SimDetection> observe(const FieldMap& map, const Pose2& T_world_body, const CameraModel& camera,
                                  const DetectionNoise& noise, std::mt19937& rng);

/// Only the observations of a simulated frame.
std::vector<Observation> observations_of(const std::vector<SimDetection>& detections);

}  // namespace ilm::sim
