# ilm-sim: the field simulator that stands in for the robot (ilm::SimConfig,
# common/config/include/ilm/config/sim_config.hpp).
#
# Read by `ilm-sim --config FILE` (ilm::load_sim_config, common/config/src/sim_config.cpp). Every key
# is optional and defaults to the value shown here (the paper's simulation, "Simulation"); an unknown
# key, a value of the wrong type or out of range is an error naming the file and the key. Each key
# has a command-line option of the same name with dashes (frame_rate -> --frame-rate); a value given
# on the command line overrides the file. The DDS settings (--domain, --dds-profiles) are
# command-line only, as for every service. Lengths in metres, times in seconds.
#
# ilm-sim publishes `detections` (body frame), `odometry` and `sim/ground_truth` (at the odometry
# rate) and `health` (every second). Simulation time starts at the wall-clock time of the start and
# runs in real time; every sample is stamped with it.

# Key of every published sample: the robot this simulator stands in for. 1 to 32 characters.
# The environment variable ILM_ROBOT_ID, like --robot-id, overrides it.
robot_id: robot1

# Field description file (config/field/*.yaml), relative to this file's directory unless absolute.
# Absent or empty: the built-in RoboCup AdultSize field. Venue landmarks (extra_landmarks) are
# detected like the derived ones.
# field: ../field/adult_size.yaml

# --- Trajectory --------------------------------------------------------------------------------
# The robot stands on its own half's touch line facing the field (the rules' start position),
# walks to the first waypoint and then laps the shape, walking each straight leg facing its
# direction of travel and turning in place at the corners.
#   rectangle:   the four goal-area corners (the paper's simulation)
#   c, x, zigzag: the shapes of the paper's field test ("Field Test")
#   random_walk: 12 waypoints drawn from `seed`
shape: rectangle

# Walking speed on straight legs [m/s]. > 0.
speed: 0.5

# Turning rate in place at the corners [rad/s]. > 0.
turn_rate: 1.0

# Time standing on the touch line before walking in [s] (waiting for kick-off). >= 0.
standing_time: 2.0

# Where on the own touch line the robot starts: x = -start_x_fraction * field_length / 2 (0 the
# halfway line, 1 the goal line; the side, left or right, is that of the first waypoint). Simulated
# teammates start apart with different values (config/deploy/sim_team.yaml). In [0, 1].
start_x_fraction: 0.5

# --- When to stop ------------------------------------------------------------------------------
# The run ends at the earlier of the two limits that are set; 0 is no limit, and with both 0 it
# runs until SIGINT or SIGTERM. On the command line, --laps or --duration replaces both keys.
# Laps of the shape after the walk in from the touch line. >= 0 (fractions allowed).
laps: 0
# Simulation time [s]. >= 0.
duration: 0

# --- Rates -------------------------------------------------------------------------------------
# Detection frames per second (the camera's frame rate) [Hz]. In (0, 1000].
frame_rate: 20
# Odometry and ground-truth samples per second [Hz]. In (0, 1000].
odometry_rate: 100

# --- Odometry noise ----------------------------------------------------------------------------
# Uniform +-this [m and rad] added to position and heading every 10 ms: a random walk (the paper's
# 0.02). Scaled so that the drift per second does not depend on odometry_rate. >= 0.
odometry_noise: 0.02

# --- Randomness --------------------------------------------------------------------------------
# Seed of every random draw (detection noise, odometry noise, the random walk): two runs with the
# same settings publish the same samples, frame for frame. Integer in [0, 4294967295].
seed: 1

# --- Detections --------------------------------------------------------------------------------
# Uniform +-this noise on each body-frame coordinate of a detection [m] (the paper's 0.5). >= 0.
noise: 0.5
# Probability that a detection reports one of the other three landmark types. In [0, 1].
misclassification: 0.0
# Expected number of spurious detections per frame (Poisson), anywhere in the camera's view.
# In [0, 64].
false_positives: 0.0
# Probability that a visible landmark is not reported. In [0, 1].
miss_rate: 0.0

# --- Camera ------------------------------------------------------------------------------------
# Farthest detected landmark [m]. > min_range.
range: 7.0
# Nearest detected landmark [m]: closer ones are below the image. >= 0.
min_range: 0.3
# Horizontal field of view [deg] (the paper's ZED 2i: 110). In (0, 360].
fov: 110

# --- Camera mode (docs/camera.md) -------------------------------------------------------------
# false: the paper's body-frame detections (noise, min_range, fov above). true: a camera on a
# scanning head on a swaying torso renders the visible landmarks into pixels through the robot
# file's camera model (its image bounds and distortion decide what is seen, `range` still limits
# the detector), with the robot file's pixel noise, IMU tilt error and head encoder errors, plus the
# misclassification, false positives and misses above. Frames then carry pixels, the intrinsics and
# the measured head and torso angles; ilm-sim publishes them on `camera_detections` instead of
# `detections` (config/deploy/sim_camera.yaml), ilm-make-sample-log --camera writes them to a log.
camera_mode: false
# Robot file (config/robot/*.yaml), relative to this file's directory unless absolute. Required
# in camera mode.
# robot: ../robot/adultsize.yaml
# The head sweeps its yaw in +-head_yaw_amplitude [deg] (in [0, 120]) at head_scan_frequency [Hz]
# (in [0, 5]), its pitch following the distance of interest: 5 m ahead at the sweep's centre, 1.5 m
# at its ends.
head_yaw_amplitude: 60
head_scan_frequency: 0.25
# While walking, the torso sways: roll +-sway_roll [deg] once per two steps, pitch +-sway_pitch
# [deg] once per step, at gait_frequency steps per second [Hz] (in [0, 10]). Amplitudes in [0, 20].
gait_frequency: 1.8
sway_roll: 2.0
sway_pitch: 1.0
# Correlation time [s] of the IMU's tilt error (a Gauss-Markov process with the robot file's
# imu_tilt_sigma_deg): a state estimator's tilt drifts slowly rather than jumping frame by frame. > 0.
tilt_error_time: 2.0

# --- A game (config/deploy/sim_game.yaml) -------------------------------------------------------
# Game script (config/games/*.yaml), relative to this file's directory unless absolute: the
# GameController's states, penalties (the robot carried to a put-back pose), placements for a half
# and kidnaps, at simulation times. The robot is moved as the script says (and walks back to its
# trajectory), and `ilm-sim --gamecontroller ADDRESS:PORT` sends the GameController packets of the
# script there. Absent or empty: no game, the robot walks its trajectory undisturbed.
# game_script: ../games/sim_game.yaml
