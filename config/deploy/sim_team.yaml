# A simulated team of three robots on one machine and one DDS domain (team sharing,
# docs/team-and-security.md): each robot has its own simulator, perception adapter, ILM solver and
# fusion, keyed by its --robot-id (every robot-specific topic carries robot_id as its key, and every
# service reads only its own robot's samples). Each fusion shares its fused pose on `team/pose` in
# the DDS partition team_<team> (--team, default team1; --team-rate, default 10 Hz), where every
# teammate reads it (ilm::dds::TeammatePoses, common/dds/include/ilm/dds/team.hpp). The monitor
# records robot1's topics and, with --team, watches the whole team on team/pose: per robot the
# accuracy of its team/pose against its ground truth and the age of its newest pose (report.json
# `team`), one line per robot in the live view, and every robot's tracks in trajectory.png. Run it
# with
#   build/release/tools/ilm-launch config/deploy/sim_team.yaml --duration 60
# Keys as in config/deploy/sim.yaml; `name` gives each entry its own prefix and log file (the
# command is the same service three times). Health samples are keyed by the process name, so each
# process gets its own --process-name. The fusion checkpoint file defaults to one per robot and
# domain (ilm-fusion-<robot>-domain<N>.json), so the three never share one.
#
# The robots differ: robot1 walks the paper's rectangle from the right touch line, robot2 the C
# from the left touch line, robot3 the X from the right touch line nearer its goal
# (--start-x-fraction), each with its own seed.
name: sim_team
domain: 0
duration: 0
processes:
  - command: ilm-monitor
    args: [--robot-id, robot1, --team, team1]
    pass_out_dir: true
    # On a terminal, its live view refreshes in place at the bottom of ilm-launch's screen.
    terminal: true

  # --- robot1 ---
  - command: ilm-fusion
    name: ilm-fusion-robot1
    args: [--config, config/localizer/ilm.yaml, --robot-id, robot1, --process-name, ilm-fusion-robot1,
           --team, team1]
    restart: on-failure
  - command: ilm-solver
    name: ilm-solver-robot1
    args: [--config, config/localizer/ilm.yaml, --field, config/field/adult_size.yaml, --robot-id, robot1,
           --process-name, ilm-solver-robot1, --team, team1]
    restart: on-failure
  - command: ilm-perception
    name: ilm-perception-robot1
    args: [--config, config/services/perception.yaml, --robot-id, robot1, --process-name, ilm-perception-robot1]
    restart: on-failure
  - command: ilm-sim
    name: ilm-sim-robot1
    args: [--config, config/services/sim.yaml, --robot-id, robot1, --process-name, ilm-sim-robot1,
           --shape, rectangle, --seed, "1"]
    start_delay: 1.5

  # --- robot2 ---
  - command: ilm-fusion
    name: ilm-fusion-robot2
    args: [--config, config/localizer/ilm.yaml, --robot-id, robot2, --process-name, ilm-fusion-robot2,
           --team, team1]
    restart: on-failure
  - command: ilm-solver
    name: ilm-solver-robot2
    args: [--config, config/localizer/ilm.yaml, --field, config/field/adult_size.yaml, --robot-id, robot2,
           --process-name, ilm-solver-robot2, --team, team1]
    restart: on-failure
  - command: ilm-perception
    name: ilm-perception-robot2
    args: [--config, config/services/perception.yaml, --robot-id, robot2, --process-name, ilm-perception-robot2]
    restart: on-failure
  - command: ilm-sim
    name: ilm-sim-robot2
    args: [--config, config/services/sim.yaml, --robot-id, robot2, --process-name, ilm-sim-robot2,
           --shape, c, --seed, "2"]
    start_delay: 1.5

  # --- robot3 ---
  - command: ilm-fusion
    name: ilm-fusion-robot3
    args: [--config, config/localizer/ilm.yaml, --robot-id, robot3, --process-name, ilm-fusion-robot3,
           --team, team1]
    restart: on-failure
  - command: ilm-solver
    name: ilm-solver-robot3
    args: [--config, config/localizer/ilm.yaml, --field, config/field/adult_size.yaml, --robot-id, robot3,
           --process-name, ilm-solver-robot3, --team, team1]
    restart: on-failure
  - command: ilm-perception
    name: ilm-perception-robot3
    args: [--config, config/services/perception.yaml, --robot-id, robot3, --process-name, ilm-perception-robot3]
    restart: on-failure
  - command: ilm-sim
    name: ilm-sim-robot3
    args: [--config, config/services/sim.yaml, --robot-id, robot3, --process-name, ilm-sim-robot3,
           --shape, x, --seed, "3", --start-x-fraction, "0.7"]
    start_delay: 1.5
