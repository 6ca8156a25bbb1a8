#include "ilm/camera/camera_pose.hpp"

#include <algorithm>
#include <cmath>

namespace ilm::camera {

bool CameraPose::is_finite() const {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && std::isfinite(roll) &&
         std::isfinite(pitch) && std::isfinite(yaw);
}

Eigen::Matrix3d rotation_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d rpy_of(const Eigen::Matrix3d& r) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): R(2,0) = -sin(pitch), R(2,1) / R(2,2) = tan(roll),
  // R(1,0) / R(0,0) = tan(yaw).
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  return {std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0))};
}

const Eigen::Matrix3d& link_from_optical() {
  // Columns: the optical x (right), y (down), z (forward) axes in the link frame.
  static const Eigen::Matrix3d r = (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();
  return r;
}

Eigen::Isometry3d to_isometry(const CameraPose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation_rpy(p.roll, p.pitch, p.yaw);
  t.translation() = p.position();
  return t;
}

CameraPose camera_pose_of(const Eigen::Isometry3d& t) {
  const Eigen::Vector3d rpy = rpy_of(t.linear());
  const Eigen::Vector3d p = t.translation();
  return {p.x(), p.y(), p.z(), rpy.x(), rpy.y(), rpy.z()};
}

Eigen::Isometry3d body_from_camera(const RobotKinematics& robot, const HeadAngles& head,
                                   const TorsoTilt& torso) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(0.0, 0.0, robot.torso_pivot_height));
  t.rotate(rotation_rpy(torso.roll, torso.pitch, 0.0));
  t.translate(robot.neck_offset);
  t.rotate(rotation_rpy(0.0, head.pitch, head.yaw));
  t.translate(robot.camera_offset);
  t.rotate(rotation_rpy(0.0, robot.camera_mount_pitch, 0.0));
  return t;
}

CameraPose camera_pose_of(const RobotKinematics& robot, const HeadAngles& head, const TorsoTilt& torso) {
  return camera_pose_of(body_from_camera(robot, head, torso));
}

}  // namespace ilm::camera
