#pragma once
// A robot file (config/robot/<name>.yaml): the fixed chain from the ground to the camera, the
// camera's intrinsics and distortion, the sensors' errors and the projection's limits, for the
// perception adapter's camera model (ilm/camera, docs/camera.md).
//
// Keys (kinematics and camera required, the rest optional; lengths in metres, angles in degrees):
//   name
//   kinematics: torso_pivot_height, neck_offset: {x, y, z}, camera_offset: {x, y, z},
//               camera_mount_pitch_deg
//   camera: fx, fy, cx, cy, width, height, distortion_model (plumb_bob | equidistant),
//           distortion (plumb_bob: [k1, k2, p1, p2, k3]; equidistant: [k1, k2, k3, k4])
//   errors: pixel_sigma [px], imu_tilt_sigma_deg, head_yaw_sigma_deg, head_pitch_sigma_deg
//   projection: max_range, min_depression_deg
// An unknown or missing key, a value of the wrong type or out of range throws ilm::ConfigError
// naming the file, the dotted key (`camera.distortion`) and the reason.

#include <string>

#include "ilm/camera/camera_pose.hpp"
#include "ilm/camera/ground_projection.hpp"
#include "ilm/camera/intrinsics.hpp"
#include "ilm/config/config_error.hpp"

namespace ilm {

struct RobotConfig {
  std::string name;
  camera::RobotKinematics kinematics;
  camera::Intrinsics camera;
  camera::SensorErrors errors;
  double max_range = 9.0;                      ///< [m] ground points farther are refused
  double min_depression = 1.0 * M_PI / 180.0;  ///< [rad] rays closer to the horizon are refused

  /// The projection settings of this robot: its limits, its pixel sigma and the camera
  /// orientation's sigmas its sensor errors give (camera::camera_orientation_sigmas).
  camera::ProjectionConfig projection() const;
};

/// Reads and validates a robot file.
RobotConfig load_robot_config(const std::string& path);

}  // namespace ilm
