#include "ilm/camera/camera_frame.hpp"

#include <cmath>

namespace ilm::camera {

FrameProjector::FrameProjector(const ProjectionConfig& config, std::optional<RobotDescription> robot)
    : config_(config), robot_(std::move(robot)) {}

std::optional<CameraPose> FrameProjector::pose_of(const CameraFrame& frame) const {
  if (frame.camera_pose) return frame.camera_pose;
  if (!robot_) return std::nullopt;
  return camera_pose_of(robot_->kinematics, frame.head, frame.torso);
}

std::optional<std::string> FrameProjector::project(const CameraFrame& frame, std::vector<Observation>& out) {
  out.clear();
  if (!frame.camera_pose && !robot_)
    return std::string("head and torso angles need the robot's kinematics (--robot FILE)");
  if (!frame.intrinsics && !robot_)
    return std::string("no camera intrinsics (and no robot file to take them from)");
  const Intrinsics& intrinsics = frame.intrinsics ? *frame.intrinsics : robot_->intrinsics;
  if (const auto error = check_intrinsics(intrinsics)) return "camera: " + *error;
  const std::optional<CameraPose> pose = pose_of(frame);
  if (!pose || !pose->is_finite()) return std::string("the camera pose is not finite");
  if (!std::isfinite(frame.head.yaw) || !std::isfinite(frame.head.pitch) ||
      !std::isfinite(frame.torso.roll) || !std::isfinite(frame.torso.pitch))
    return std::string("head or torso angles are not finite");
  const GroundProjector projector(intrinsics, config_);
  pixels_.clear();
  for (const PixelDetection& d : frame.pixels) pixels_.push_back(d.pixel);
  projector.project(*pose, pixels_, projections_, &counts_);
  for (std::size_t i = 0; i < frame.pixels.size(); ++i) {
    if (!projections_[i].point) continue;
    Observation o;
    o.type = frame.pixels[i].type;
    o.p_body = projections_[i].point->p_body;
    o.covariance = projections_[i].point->covariance;
    o.confidence = frame.pixels[i].confidence;
    out.push_back(o);
  }
  return std::nullopt;
}

}  // namespace ilm::camera
