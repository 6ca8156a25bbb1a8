# The simulated robot, end to end on this machine (loopback DDS): ilm-sim stands in for the robot's
# camera and state estimator, ilm-perception turns detections into landmarks, ilm-solver runs ILM
# and ilm-fusion fuses its estimates with odometry. Run it with
#   build/release/tools/ilm-launch config/deploy/sim.yaml --duration 60
# Keys (see tools/ilm-launch and docs/services.md, "ilm-launch"):
#   name        the run folder's prefix (runs/<name>-<time>/)
#   domain      DDS domain of every process (--domain overrides)
#   duration    [s] stop after this; 0 = until Ctrl-C (--duration overrides)
#   processes   each: command (a service of this build or a path), args, dds (pass --domain),
#               pass_out_dir (pass --out <run folder>), terminal (when ilm-launch runs on a
#               terminal, the process gets a pseudo-terminal and its redraws stay at the bottom
#               of the screen; one process at most), may_exit, restart (never | on-failure),
#               max_restarts, start_delay [s], member (DDS-Security identity), nice (-20..19:
#               the niceness of the process and all its threads; unset: the launcher's own;
#               below 0 needs root), launch (false: not started by ilm-launch, only a systemd
#               unit), description (one line, the unit's), component (its name in ilm-node:
#               see compose), systemd (unit: false for no unit;
#               args: extra arguments of the unit only; out_dir: the unit's --out)
#   systemd     target and description of the machine's systemd target (ilm-launch
#               --emit-systemd DIR writes the units; see config/deploy/robot.yaml)
#   compose     true: the processes with a `component` (perception, solver, amcl, fusion,
#               gamecontroller) run as one ilm-node process, each with its own args
#               (docs/composition.md; config/deploy/sim_composed.yaml); false, the default here:
#               each runs its own executable
name: sim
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
    component: fusion
    args: [--config, config/localizer/ilm.yaml]
    restart: on-failure
  - command: ilm-solver
    component: solver
    args: [--config, config/localizer/ilm.yaml, --field, config/field/adult_size.yaml]
    restart: on-failure
  - command: ilm-perception
    component: perception
    args: [--config, config/services/perception.yaml]
    restart: on-failure
  - command: ilm-sim
    args: [--config, config/services/sim.yaml]
    start_delay: 1.0
    # The simulator stands in for the robot and the world: restarted within the run (killed, a
    # crash), it resumes the walk at the time of now from its resume point in the run folder
    # (--out), as a robot walks on while its software restarts; a new run starts afresh.
    pass_out_dir: true
    restart: on-failure
