# The simulated team of config/deploy/sim_team.yaml with DDS-Security on
# (docs/team-and-security.md): every process authenticates with its member's certificate
# (robot1..robot3; the monitor as the bench laptop), and team/pose is access-controlled and
# encrypted in the partition team_bitbots; an intruder on the domain reads and injects nothing
# (tests/integration/test_security.cpp). Create the team's files once (rerunnable; the keys stay out
# of git):
#   deploy/security/make-certs.sh deploy/security/team.example.yaml
# then run
#   build/release/tools/ilm-launch config/deploy/sim_team_secure.yaml --duration 60
# Keys as in config/deploy/sim_team.yaml, plus
#   security   enabled (the switch), dir (make-certs.sh's output), scope (team | all), team, member
#              (the identity of processes that name none); each process's `member` picks its identity.
name: sim_team_secure
domain: 0
duration: 0
security:
  enabled: true                               # the one switch: false runs the same team in the clear
  dir: deploy/security/generated/bitbots      # make-certs.sh's output for team.example.yaml
  scope: team                                 # team: team/* protected; all: every topic
  team: bitbots
processes:
  - command: ilm-monitor
    member: bench
    args: [--robot-id, robot1]
    pass_out_dir: true
    # On a terminal, its live view refreshes in place at the bottom of ilm-launch's screen.
    terminal: true

  # --- robot1 ---
  - command: ilm-fusion
    name: ilm-fusion-robot1
    member: robot1
    args: [--config, config/localizer/ilm.yaml, --robot-id, robot1, --process-name, ilm-fusion-robot1,
           --team, bitbots]
    restart: on-failure
  - command: ilm-solver
    name: ilm-solver-robot1
    member: robot1
    args: [--config, config/localizer/ilm.yaml, --field, config/field/adult_size.yaml, --robot-id, robot1,
           --process-name, ilm-solver-robot1]
    restart: on-failure
  - command: ilm-perception
    name: ilm-perception-robot1
    member: robot1
    args: [--config, config/services/perception.yaml, --robot-id, robot1, --process-name, ilm-perception-robot1]
    restart: on-failure
  - command: ilm-sim
    name: ilm-sim-robot1
    member: robot1
    args: [--config, config/services/sim.yaml, --robot-id, robot1, --process-name, ilm-sim-robot1,
           --shape, rectangle, --seed, "1"]
    start_delay: 1.5

  # --- robot2 ---
  - command: ilm-fusion
    name: ilm-fusion-robot2
    member: robot2
    args: [--config, config/localizer/ilm.yaml, --robot-id, robot2, --process-name, ilm-fusion-robot2,
           --team, bitbots]
    restart: on-failure
  - command: ilm-solver
    name: ilm-solver-robot2
    member: robot2
    args: [--config, config/localizer/ilm.yaml, --field, config/field/adult_size.yaml, --robot-id, robot2,
           --process-name, ilm-solver-robot2]
    restart: on-failure
  - command: ilm-perception
    name: ilm-perception-robot2
    member: robot2
    args: [--config, config/services/perception.yaml, --robot-id, robot2, --process-name, ilm-perception-robot2]
    restart: on-failure
  - command: ilm-sim
    name: ilm-sim-robot2
    member: robot2
    args: [--config, config/services/sim.yaml, --robot-id, robot2, --process-name, ilm-sim-robot2,
           --shape, c, --seed, "2"]
    start_delay: 1.5

  # --- robot3 ---
  - command: ilm-fusion
    name: ilm-fusion-robot3
    member: robot3
    args: [--config, config/localizer/ilm.yaml, --robot-id, robot3, --process-name, ilm-fusion-robot3,
           --team, bitbots]
    restart: on-failure
  - command: ilm-solver
    name: ilm-solver-robot3
    member: robot3
    args: [--config, config/localizer/ilm.yaml, --field, config/field/adult_size.yaml, --robot-id, robot3,
           --process-name, ilm-solver-robot3]
    restart: on-failure
  - command: ilm-perception
    name: ilm-perception-robot3
    member: robot3
    args: [--config, config/services/perception.yaml, --robot-id, robot3, --process-name, ilm-perception-robot3]
    restart: on-failure
  - command: ilm-sim
    name: ilm-sim-robot3
    member: robot3
    args: [--config, config/services/sim.yaml, --robot-id, robot3, --process-name, ilm-sim-robot3,
           --shape, x, --seed, "3", --start-x-fraction, "0.7"]
    start_delay: 1.5
