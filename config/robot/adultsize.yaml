# An AdultSize humanoid (RoboCup Humanoid League AdultSize: 1.3 to 1.8 m tall), here a 1.35 m
# robot with a 70 degree webcam-class camera in its head. Read by ilm-localize --robot and the
# simulator's camera mode (docs/camera.md). Lengths in metres, angles in degrees.
# The frames: body (base_footprint) on the ground under the robot, x forward, y left, z up; the
# torso tilts (IMU roll, pitch) about its pivot at the hips; the head turns (yaw, then pitch,
# down positive) about the neck joint; the camera sits at camera_offset in the head.
name: adultsize
kinematics:
  torso_pivot_height: 0.70          # hip joints above the ground, standing with bent knees
  neck_offset: {x: 0.0, y: 0.0, z: 0.48}    # neck joint from the hips in the torso: 1.18 m high
  camera_offset: {x: 0.06, y: 0.0, z: 0.07} # optical centre from the neck joint in the head: 1.25 m
  camera_mount_pitch_deg: 0.0       # the camera looks along the head's x axis
camera:
  # 640 x 480 at fx = 460 px: 70 degrees horizontally, 55 vertically; mild barrel distortion of a
  # webcam lens (plumb-bob, as ROS CameraInfo and OpenCV's calibration give it).
  width: 640
  height: 480
  fx: 460.0
  fy: 460.0
  cx: 319.5
  cy: 239.5
  distortion_model: plumb_bob
  distortion: [-0.10, 0.03, 0.0005, -0.0003, 0.0]   # k1, k2, p1, p2, k3
errors:
  pixel_sigma: 1.5             # [px] where the detector puts a line intersection's pixel
  imu_tilt_sigma_deg: 0.5      # torso roll and pitch of the state estimator while walking
  head_yaw_sigma_deg: 0.3      # servo encoder resolution (0.09 deg) plus gear backlash
  head_pitch_sigma_deg: 0.3
projection:
  max_range: 9.0               # [m] farther ground points are too uncertain in range to use
  min_depression_deg: 1.0      # rays within 1 degree of the horizon are refused
