# The simulated robot from pixels, end to end on this machine (loopback DDS): ilm-sim in camera mode
# (config/services/sim_camera.yaml) publishes `camera_detections` (the pixels a camera on the
# AdultSize robot's scanning head sees, its model, the head and torso angles as the robot measures
# them), ilm-perception projects them onto the field with the same robot file's chain (each point
# with its covariance), ilm-solver runs ILM with covariance weights and ilm-fusion fuses its
# estimates with odometry. The same structure as config/deploy/sim.yaml (its keys are documented
# there); docs/camera.md, "The live path". Run it with
#   build/release/tools/ilm-launch config/deploy/sim_camera.yaml --duration 60
# tools/sim_camera_accuracy.sh runs it over several seeds and shapes and prints the accuracy.
name: sim_camera
domain: 0
duration: 0
processes:
  - command: ilm-monitor
    pass_out_dir: true
    # On a terminal, its live view refreshes in place at the bottom of ilm-launch's screen.
    terminal: true
    restart: on-failure
  - command: ilm-fusion
    args: [--config, config/localizer/ilm.yaml]
    restart: on-failure
  - command: ilm-solver
    args: [--config, config/localizer/ilm.yaml, --field, config/field/adult_size.yaml]
    restart: on-failure
  # --robot: the chain that turns the head and torso angles into the camera's pose, and the sensor
  # errors and limits of the projection; the simulator's robot file.
  - command: ilm-perception
    args: [--config, config/services/perception.yaml, --robot, config/robot/adultsize.yaml]
    restart: on-failure
  - command: ilm-sim
    args: [--config, config/services/sim_camera.yaml]
    start_delay: 1.0
