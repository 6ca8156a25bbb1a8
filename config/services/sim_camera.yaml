# ilm-sim in camera mode (docs/camera.md), for config/deploy/sim_camera.yaml: the robot's camera on
# its scanning head renders the visible landmarks into pixels through the robot file's camera
# model, with the robot file's sensor errors (pixel noise, IMU tilt error, head encoder errors),
# and ilm-sim publishes them on `camera_detections`. Every key not given here is config/services/
# sim.yaml's default (the keys and their meaning are documented there); the detector makes no other
# mistake (misclassification, false positives and misses 0, as the paper's default), so that the
# run measures the camera chain. Paths are relative to this file's directory.
camera_mode: true
robot: ../robot/adultsize.yaml
# The head sweeps +-60 deg at 0.25 Hz; the torso sways 2 deg roll, 1 deg pitch at 1.8 steps/s.
head_yaw_amplitude: 60
head_scan_frequency: 0.25
gait_frequency: 1.8
sway_roll: 2.0
sway_pitch: 1.0
tilt_error_time: 2.0
# The detector reports nothing farther than this [m] (the robot file's projection refuses ground
# points beyond 9 m anyway).
range: 7.0
