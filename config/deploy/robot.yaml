# What runs on the robot when the primary solver runs offboard (docs/deployments.md): perception, fusion, an onboard ILM solver as the backup, and, in simulation, ilm-sim in
# place of the robot's camera and state estimator (on a real robot, delete the ilm-sim entry: the
# vision and the walking engine publish detections and odometry). Run it on the robot with
#   ILM_DDS_ADDRESS=<robot IP> ILM_DDS_PEERS=<laptop IP> build/release/tools/ilm-launch config/deploy/robot.yaml
# and config/deploy/laptop.yaml on the laptop. pose_estimate has EXCLUSIVE ownership: fusion takes
# the offboard solver's estimates (strength 20) while they arrive, falls back to the onboard
# solver (strength 10) within 250 ms when they stop (link cut, laptop gone: the 200 ms deadline),
# and returns to the offboard one when it is back. Keys as in config/deploy/sim.yaml, plus
#   compose       true (here): fusion, the onboard solver and perception run as one ilm-node
#                 process, which costs the robot's computer less than three processes
#                 (docs/composition.md); false: each runs its own executable, with the same args
#   dds_profiles  the participant file every process gets (--dds-profiles); the addresses come
#                 from ILM_DDS_ADDRESS and ILM_DDS_PEERS (or ILM_DDS_DISCOVERY_SERVER with
#                 config/dds/two_host_discovery.xml), see config/dds/two_host.xml.
#
# The robot's systemd units (deploy/systemd/, ilm-robot.target) are generated from this file:
#   deploy/systemd/generate.sh
# The units read the domain, the participant file and the addresses from /etc/ilm/ilm.env instead
# of dds_profiles and --domain.
name: robot
domain: 0
duration: 0
dds_profiles: config/dds/two_host.xml
compose: true
systemd:
  target: ilm-robot.target
  description: ILM localization on the robot
processes:
  # The onboard recorder: sees every topic of the robot, also while the link is down, so its
  # report.json says which solver fed fusion when (pose_source_changes, with the gap of each).
  # No unit: on the field the laptop's monitor records.
  - command: ilm-monitor
    name: ilm-monitor-onboard
    args: [--no-live]
    pass_out_dir: true
    systemd: {unit: false}
  - command: ilm-fusion
    component: fusion
    description: fusion filter (odometry + pose estimates -> fused_state), on the robot
    args: [--config, config/localizer/ilm.yaml]
    restart: on-failure
  # The backup: the same ILM solver, a lower strength, its own names in pose_estimate and health.
  - command: ilm-solver
    component: solver
    name: ilm-solver-onboard
    description: onboard ILM solver, the backup (ownership strength 10), on the robot
    args: [--config, config/localizer/ilm.yaml, --field, config/field/adult_size.yaml, --strength, "10",
           --solver-name, ilm-onboard, --process-name, ilm-solver-onboard]
    restart: on-failure
    max_restarts: 10
  # A second backup below the onboard solver: a unit only (ilm-launch does not start it), which
  # a robot enables by hand (deploy/systemd/README.md).
  - command: ilm-amcl
    component: amcl
    launch: false
    description: aMCL solver, an alternative backup (strength 5), on either machine
    args: [--config, config/localizer/ilm.yaml, --field, config/field/adult_size.yaml, --strength, "5"]
    restart: on-failure
  - command: ilm-perception
    component: perception
    description: perception adapter (detections -> landmarks), on the robot
    args: [--config, config/services/perception.yaml]
    restart: on-failure
  # The GameController bridge is optional and runs from its own file beside this one:
  # config/deploy/robot_gamecontroller.yaml (team and player number, and on a field
  # --listen-address 0.0.0.0 for the GameController's broadcasts to port 3838).
  # No unit: on a real robot the vision and the walking engine publish detections and odometry.
  - command: ilm-sim
    args: [--config, config/services/sim.yaml]
    start_delay: 1.0
    systemd: {unit: false}
