#pragma once
// The `camera_detections` IDL type (idl/ilm_msgs.idl) and the camera library's CameraFrame
// (ilm/camera/camera_frame.hpp), both ways. A sample from the wire is checked first: a frame whose
// model is missing or absurd, or whose pose or angles are not finite, is malformed as a whole and
// gets a fault (the reader drops and counts it); a pixel's own faults (outside the image, not
// finite, an unknown type) are left to the projection and the detection filter, which count them
// per pixel.

#include <array>
#include <cstddef>
#include <optional>
#include <string>

#include "ilm/camera/camera_frame.hpp"
#include "ilm_msgs/ilm_msgs.h"

namespace ilm::dds {

/// Why a `camera_detections` sample as a whole cannot be projected.
enum class CameraSampleFault : std::size_t {
  NoModel = 0,  ///< the camera model is all zero (the writer sent none)
  BadModel,     ///< intrinsics not finite or implausible, or an unknown distortion model
  BadPose,      ///< camera pose or head and torso angles not finite
  Count
};
inline constexpr std::size_t kCameraSampleFaultCount = static_cast<std::size_t>(CameraSampleFault::Count);
/// "camera_no_model", "camera_bad_model", "camera_bad_pose": the spelling of health details.
const char* to_string(CameraSampleFault fault);

struct CameraSampleError {
  CameraSampleFault fault = CameraSampleFault::BadModel;
  std::string reason;  ///< for a log line: which value and why
};

/// Plausibility bounds of a camera model from the wire, beyond check_intrinsics (finite, > 0): a
/// real camera's image is at most this many pixels a side, its focal length at least 1 px and at
/// most 1e6 px, its principal point inside the image, and its distortion coefficients at most this
/// large in magnitude.
inline constexpr unsigned kMaxImageSide = 16384;
inline constexpr double kMaxFocalLength = 1e6;
inline constexpr double kMaxDistortionCoefficient = 1e3;

/// The intrinsics of a sample's model, or why they are unusable.
std::optional<CameraSampleError> intrinsics_from_msg(const msg::CameraModel& model, camera::Intrinsics& out);
msg::CameraModel to_msg(const camera::Intrinsics& intrinsics);

/// The camera frame of a sample: its intrinsics, its pose whole (has_camera_pose) or its head and
/// torso angles, and its pixels (an enumerator outside the IDL's becomes an invalid LandmarkType,
/// which the detection filter counts as unknown_type). nullopt when usable; `out` is then set.
std::optional<CameraSampleError> from_msg(const msg::CameraDetections& sample, camera::CameraFrame& out);

/// A `camera_detections` sample of `frame`, which must carry its intrinsics (else
/// std::invalid_argument). Pixels beyond the IDL's bound of 256 are left out.
msg::CameraDetections to_msg(const camera::CameraFrame& frame, const std::string& robot_id,
                             const msg::TimeStamp& stamp, unsigned long long frame_id,
                             const std::string& camera_id);

}  // namespace ilm::dds
