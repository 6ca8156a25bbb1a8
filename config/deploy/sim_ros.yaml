# The simulated robot of sim.yaml, end to end on this machine (loopback DDS), plus ilm-ros-bridge:
# the same pipeline, and its localization as a ROS 2 node sees it (docs/ros.md): /ilm/pose,
# /ilm/status, and /initialpose, /vision/markings, /vision/goalposts and /odom taken in. Namespace
# empty (/ilm/pose); a robot of a team would pass --namespace robotN. Run it with
#   build/release/tools/ilm-launch config/deploy/sim_ros.yaml --duration 60
# and, on a machine with ROS 2 on the same domain (ROS_DOMAIN_ID=0, loopback or ROS_STATIC_PEERS):
#   ros2 topic echo /ilm/pose
# Keys (see tools/ilm-launch and docs/services.md, "ilm-launch"):
#   name        the run folder's prefix (runs/<name>-<time>/)
#   domain      DDS domain of every process (--domain overrides)
#   duration    [s] stop after this; 0 = until Ctrl-C (--duration overrides)
#   processes   each: command (a service of this build or a path), args, dds (pass --domain),
#               pass_out_dir (pass --out <run folder>), may_exit, restart (never | on-failure),
#               max_restarts, start_delay [s], member (DDS-Security identity), nice (-20..19:
#               the niceness of the process and all its threads; unset: the launcher's own;
#               below 0 needs root), launch (false: not started by ilm-launch, only a systemd
#               unit), description (one line, the unit's), systemd (unit: false for no unit;
#               args: extra arguments of the unit only; out_dir: the unit's --out)
#   systemd     target and description of the machine's systemd target (ilm-launch
#               --emit-systemd DIR writes the units; see config/deploy/robot.yaml)
name: sim_ros
domain: 0
duration: 0
processes:
  # The consumers start first so that no early frame is lost to discovery. The monitor records
  # the run and writes report.json, log.jsonl and trajectory.png into the run folder.
  - command: ilm-monitor
    pass_out_dir: true
    # On a terminal, its live view refreshes in place at the bottom of ilm-launch's screen.
    terminal: true
    # A monitor that dies must not end the localization it watches; a restarted one records and
    # reports from its start on (into the same run folder).
    restart: on-failure
  - command: ilm-fusion
    args: [--config, config/localizer/ilm.yaml]
    restart: on-failure
  - command: ilm-solver
    args: [--config, config/localizer/ilm.yaml, --field, config/field/adult_size.yaml]
    restart: on-failure
  - command: ilm-perception
    args: [--config, config/services/perception.yaml]
    restart: on-failure
  - command: ilm-ros-bridge
    args: [--namespace, ""]
    restart: on-failure
  - command: ilm-sim
    args: [--config, config/services/sim.yaml]
    start_delay: 1.0
