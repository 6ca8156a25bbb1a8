#pragma once
// What a ROS team's vision publishes (soccer_vision_3d_msgs of ros-sports/soccer_interfaces) as the
// core's observations, for the `detections` topic: marking intersections with 2, 3 or 4 rays are
// L, T and X landmarks, goal posts are the ground point under their bounding box's centre.
// Positions are in the header's frame, which must be the robot's body frame (base_footprint: x
// forward, y left, on the ground); z is dropped. Ellipses and segments are not landmarks of ours
// and are left out (counted, not as drops).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ilm/core/model/landmark.hpp"
#include "ilm/ros/drops.hpp"
#include "ilm/ros/types.hpp"

namespace ilm::ros {

struct VisionLimits {
  /// The body frame the positions must be in; a sample in another frame is dropped whole
  /// (wrong_frame). An empty frame_id is taken as this frame.
  std::string body_frame = "base_footprint";
  /// The confidence of an item whose Confidence is -1 (CONFIDENCE_UNKNOWN): the middle of (0, 1],
  /// so that the solver weights it as neither sure nor doubtful and ilm-perception's default
  /// min_confidence (0) keeps it.
  double unknown_confidence = 0.5;
  /// [m] |x| or |y| beyond this is on no RoboCup field (ilm-perception's max_abs_coordinate).
  double max_abs_coordinate = 20.0;
  /// At most this many observations per sample (the `detections` bound); the rest are too_many.
  std::size_t max_items = 256;
};

struct VisionConversion {
  std::vector<ilm::Observation> observations;  ///< body frame, covariance unknown (zero)
  DropCounts dropped;                          ///< items (or the whole sample) refused, by reason
  std::uint64_t ignored = 0;                   ///< ellipses and segments: no landmark of ours
};

/// The landmark type of an intersection with `num_rays` rays: 2 L, 3 T, 4 X; nullopt otherwise.
std::optional<ilm::LandmarkType> intersection_type(std::int32_t num_rays);

/// The confidence in (0, 1] of a ROS Confidence value, or nullopt when it is malformed (NaN, 0 or
/// below other than -1, above 1); -1 gives `unknown`.
std::optional<double> confidence_of(float ros_confidence, double unknown);

VisionConversion from_ros(const MarkingArray& sample, const VisionLimits& limits);
VisionConversion from_ros(const GoalpostArray& sample, const VisionLimits& limits);

}  // namespace ilm::ros
