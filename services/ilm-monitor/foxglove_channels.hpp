#pragma once
// What the monitor's Foxglove WebSocket server (ilm/web/foxglove_server.hpp, `--foxglove`)
// publishes, as JSON under Foxglove's own schemas so that its 3D panel draws them in the frame
// "field" (the field frame: origin the centre spot, x toward the opponent's goal, metres):
//   /ilm/pose        foxglove.PoseInFrame   the fused pose, at each new fused state
//   /ilm/truth       foxglove.PoseInFrame   the simulator's true pose at that stamp
//   /ilm/odometry    foxglove.PoseInFrame   the odometry-only pose
//   /ilm/detections  foxglove.SceneUpdate   the newest frame's detections placed by its estimate
//                                           (spheres by type) and lines to their matched landmarks
//   /ilm/field       foxglove.SceneUpdate   the field's lines and landmarks, once per subscription
//   /ilm/state       ilm.LiveState          everything the page shows (docs/web-view.md)

#include <cstdint>
#include <string>
#include <vector>

#include "ilm/core/model/field_map.hpp"
#include "ilm/core/model/pose2.hpp"
#include "ilm/web/foxglove_server.hpp"

namespace ilm::foxglove {

enum Channel : std::uint32_t { kPose = 1, kTruth, kOdometry, kDetections, kField, kState };

std::vector<web::FoxgloveChannel> channels();

/// foxglove.PoseInFrame of `pose` at `stamp` [s] in frame "field".
std::string pose_in_frame(const Pose2& pose, double stamp);

struct PlacedDetection {
  std::string type;  ///< "L", "T", "X", "goalpost"
  double x = 0.0, y = 0.0;
  bool matched = false;
  double landmark_x = 0.0, landmark_y = 0.0;
};

/// foxglove.SceneUpdate: one entity "detections" replacing the last one.
std::string detections_scene(const std::vector<PlacedDetection>& detections, double stamp);
/// foxglove.SceneUpdate: the field's lines and every landmark, an entity "field" that stays.
std::string field_scene(const FieldMap& map);

}  // namespace ilm::foxglove
