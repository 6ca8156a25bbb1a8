# A KidSize humanoid (RoboCup Humanoid League KidSize: 0.4 to 1.0 m tall), here a 0.8 m robot
# with a wide-angle fisheye camera in its head, as many KidSize teams use to see most of the field
# at once. Read by ilm-localize --robot and the simulator's camera mode (docs/camera.md). Lengths
# in metres, angles in degrees; the frames as in adultsize.yaml.
name: kidsize
kinematics:
  torso_pivot_height: 0.40          # hip joints above the ground
  neck_offset: {x: 0.0, y: 0.0, z: 0.29}    # neck joint 0.69 m above the ground
  camera_offset: {x: 0.05, y: 0.0, z: 0.06} # optical centre 0.75 m above the ground
  camera_mount_pitch_deg: 0.0
camera:
  # 800 x 600 at fx = 380 px with an equidistant (fisheye) lens: about 120 degrees horizontally.
  width: 800
  height: 600
  fx: 380.0
  fy: 380.0
  cx: 399.5
  cy: 299.5
  distortion_model: equidistant
  distortion: [0.03, -0.008, 0.001, 0.0]            # k1, k2, k3, k4
errors:
  pixel_sigma: 1.5             # [px]
  imu_tilt_sigma_deg: 0.7      # a smaller robot sways faster: a noisier tilt estimate
  head_yaw_sigma_deg: 0.3
  head_pitch_sigma_deg: 0.3
projection:
  max_range: 6.0               # [m] from 0.75 m up, farther points are poor in range
  min_depression_deg: 2.0
