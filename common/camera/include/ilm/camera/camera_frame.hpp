#pragma once
// A camera frame of detected field features, as a real robot's vision reports it (pixels, the
// camera's intrinsics, its pose given whole or as head and torso angles), and its projection into
// body-frame landmark observations with their covariances: the perception adapter's job
// (docs/camera.md). In target ilm_camera_frame, which joins the camera model to ilm_core's
// Observation; ilm_camera itself knows nothing of landmarks.

#include <optional>
#include <string>
#include <vector>

#include "ilm/camera/camera_pose.hpp"
#include "ilm/camera/ground_projection.hpp"
#include "ilm/camera/intrinsics.hpp"
#include "ilm/core/model/landmark.hpp"

namespace ilm::camera {

/// One detected feature in the image.
struct PixelDetection {
  LandmarkType type = LandmarkType::L;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  ///< [px] (u, v)
  double confidence = 1.0;
};

struct CameraFrame {
  /// The camera's intrinsics; absent = the robot's (RobotKinematics' robot file).
  std::optional<Intrinsics> intrinsics;
  /// T_body_camera of the link frame; absent = from `head` and `torso` through the robot's chain.
  std::optional<CameraPose> camera_pose;
  HeadAngles head;
  TorsoTilt torso;
  std::vector<PixelDetection> pixels;
};

/// The robot a frame needs when it does not carry everything itself.
struct RobotDescription {
  RobotKinematics kinematics;
  Intrinsics intrinsics;
};

/// Projects frames into observations and counts what it refused.
class FrameProjector {
 public:
  /// `robot` is needed for frames that give head and torso angles or no intrinsics.
  FrameProjector(const ProjectionConfig& config, std::optional<RobotDescription> robot = std::nullopt);

  /// The observations of the frame's pixels that give a ground point (with its covariance, the
  /// detection's type and confidence), in pixel order. Returns the reason when the frame as a whole
  /// cannot be projected (no pose, no intrinsics, invalid intrinsics, non-finite pose); `out` is
  /// then empty and nothing is counted.
  std::optional<std::string> project(const CameraFrame& frame, std::vector<Observation>& out);

  /// The camera pose the frame gives (whole or through the chain); nullopt without a robot for
  /// head and torso angles.
  std::optional<CameraPose> pose_of(const CameraFrame& frame) const;

  const ProjectionCounts& counts() const { return counts_; }
  const ProjectionConfig& config() const { return config_; }

 private:
  ProjectionConfig config_;
  std::optional<RobotDescription> robot_;
  ProjectionCounts counts_;
  std::vector<Eigen::Vector2d> pixels_;
  std::vector<Projection> projections_;
};

}  // namespace ilm::camera
