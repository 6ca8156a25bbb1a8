#pragma once
// The simulator's camera mode (docs/camera.md): a camera on a humanoid's head, rendering the
// visible field landmarks into pixels through the same camera model the perception adapter
// inverts (ilm/camera). The head scans (yaw sweep, pitch following the distance of interest), the
// torso sways at the gait frequency while walking; the frame reports what a real robot would: the
// pixels with detector noise, and the head and torso angles as its encoders and IMU measure them.
// Which landmarks are seen is decided by the image: in front of the camera, inside the image
// after distortion, and within the detector's range.

#include <cstdint>
#include <random>
#include <vector>

#include "ilm/camera/camera_frame.hpp"
#include "ilm/core/model/field_map.hpp"
#include "ilm/core/model/pose2.hpp"
#include "ilm/sim/camera.hpp"

namespace ilm::sim {

struct HeadScan {
  double yaw_amplitude = 60.0 * M_PI / 180.0;  ///< [rad] sweep +-this
  double frequency = 0.25;                     ///< [Hz] sweeps per second
  double focus_far = 5.0;   ///< [m] ground distance the optical axis meets at the sweep's centre
  double focus_near = 1.5;  ///< [m] ... at its ends
};

struct TorsoSway {
  double roll_amplitude = 2.0 * M_PI / 180.0;   ///< [rad] one cycle per two steps
  double pitch_amplitude = 1.0 * M_PI / 180.0;  ///< [rad] one cycle per step
  double gait_frequency = 1.8;                  ///< [Hz] steps per second
};

struct CameraViewConfig {
  camera::RobotKinematics kinematics;
  camera::Intrinsics intrinsics;
  camera::SensorErrors errors;
  HeadScan head;
  TorsoSway sway;
  double tilt_error_time = 2.0;  ///< [s] correlation time of the IMU tilt error
  double max_range = 7.0;        ///< [m] the detector reports nothing farther
};

/// The true head and torso angles at time t [s]; the torso sways only while walking.
struct HeadTorso {
  camera::HeadAngles head;
  camera::TorsoTilt torso;
};
HeadTorso true_head_torso(const CameraViewConfig& config, double t, bool walking);

/// A simulated camera frame: what the robot reports, the truth behind it, and, per pixel, the map
/// landmark it came from (-1 for a false positive).
struct CameraSimFrame {
  camera::CameraFrame reported;  ///< pixels and measured angles (intrinsics included)
  HeadTorso truth;
  std::vector<int> true_landmark;
};

class CameraView {
 public:
  /// `seed` seeds the sensor errors (IMU, encoders, pixel noise), apart from the detection draws.
  CameraView(const CameraViewConfig& config, std::uint32_t seed);

  /// The frame at time t [s] from T_world_body. Detection draws (misses, misclassification, false
  /// positives, the order) come from `rng` as in observe(); the sensor errors from this view's own
  /// generator. Frames must come in time order (the IMU error is a process in time).
  CameraSimFrame observe(const FieldMap& map, const Pose2& T_world_body, double t, bool walking,
                         const DetectionNoise& noise, std::mt19937& rng);

  const CameraViewConfig& config() const { return config_; }

 private:
  CameraViewConfig config_;
  std::mt19937 sensor_rng_;
  double tilt_error_roll_ = 0.0, tilt_error_pitch_ = 0.0, last_t_ = 0.0;
  bool started_ = false;
};

}  // namespace ilm::sim
