#pragma once
// Where the camera is on the robot: T_body_camera, the camera link frame in the body frame.
//
// Frames (docs/camera.md):
//   body (base_footprint)  on the ground under the robot: x forward, y left, z up; the field plane
//                          is z = 0.
//   camera link            at the camera's optical centre: x forward along the optical axis, y left,
//                          z up.
//   camera optical         OpenCV's: x right, y down, z forward; the link frame rotated as in ROS
//                          REP 103 (x_optical = -y_link, y_optical = -z_link, z_optical = x_link).
// Angles: R = Rz(yaw) Ry(pitch) Rx(roll), rotations about the fixed body axes applied roll first;
// positive pitch looks down, positive yaw looks left.
//
// The pose is given whole (a robot's state estimator often publishes it), or computed from the
// head's joint angles and the torso's tilt through the fixed chain of a RobotKinematics:
//   body -> (torso pivot, torso_pivot_height above the ground) -> Ry(torso pitch) Rx(torso roll)
//        -> (neck joint, neck_offset from the pivot in the torso frame) -> Rz(head yaw) Ry(head pitch)
//        -> (camera, camera_offset from the neck joint in the head frame) -> Ry(camera_mount_pitch)

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ilm::camera {

/// T_body_camera of the camera link frame: position [m] and roll, pitch, yaw [rad].
struct CameraPose {
  double x = 0.0, y = 0.0, z = 1.0;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;

  Eigen::Vector3d position() const { return {x, y, z}; }
  bool is_finite() const;
};

/// Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rotation_rpy(double roll, double pitch, double yaw);
/// The roll, pitch, yaw of a rotation (pitch in [-pi/2, pi/2]); inverse of rotation_rpy.
Eigen::Vector3d rpy_of(const Eigen::Matrix3d& rotation);

/// R_link_optical: the optical frame's axes in the camera link frame (REP 103).
const Eigen::Matrix3d& link_from_optical();

Eigen::Isometry3d to_isometry(const CameraPose& pose);
CameraPose camera_pose_of(const Eigen::Isometry3d& T_body_camera);

/// The fixed chain from the ground to the camera, one per robot (config/robot/<name>.yaml).
struct RobotKinematics {
  double torso_pivot_height = 0.6;  ///< [m] the point the torso tilts about (hips), above the ground
  /// [m] neck joint from the torso pivot, in the torso frame (x forward, y left, z up).
  Eigen::Vector3d neck_offset{0.0, 0.0, 0.45};
  /// [m] camera optical centre from the neck joint, in the head frame (after yaw and pitch).
  Eigen::Vector3d camera_offset{0.05, 0.0, 0.08};
  double camera_mount_pitch = 0.0;  ///< [rad] the camera's fixed pitch in the head, down positive

  /// [m] height of the neck joint above the ground with the torso upright.
  double neck_height() const { return torso_pivot_height + neck_offset.z(); }
};

struct HeadAngles {
  double yaw = 0.0;    ///< [rad] pan, left positive
  double pitch = 0.0;  ///< [rad] tilt, down positive
};

struct TorsoTilt {
  double roll = 0.0;   ///< [rad] IMU roll, right side down positive
  double pitch = 0.0;  ///< [rad] IMU pitch, forward lean positive
};

/// T_body_camera through the chain.
Eigen::Isometry3d body_from_camera(const RobotKinematics& robot, const HeadAngles& head,
                                   const TorsoTilt& torso);
/// The same as a CameraPose.
CameraPose camera_pose_of(const RobotKinematics& robot, const HeadAngles& head, const TorsoTilt& torso);

}  // namespace ilm::camera
