# A scripted game on the simulated robot, end to end on this machine (loopback DDS and UDP): ilm-sim
# plays config/games/sim_game.yaml (two halves, two penalties, two kidnaps; config/services/
# sim_game.yaml) and sends that game's GameController packets to ilm-gamecontroller on
# 127.0.0.1:3838; the localization reacts to the game (README, "A real GameController") and the
# monitor's report.json has the game's timeline (`game_states`) and how fast each penalty, kidnap
# and placement was recovered from (`recoveries`). Run it with
#   build/release/tools/ilm-launch config/deploy/sim_game.yaml
# It stops after 111 s: the script's 108 s, the simulator's start delay and 2 s for the last
# fused states. Keys as in config/deploy/sim.yaml.
name: sim_game
domain: 0
duration: 111
processes:
  - command: ilm-monitor
    pass_out_dir: true
    # On a terminal, its live view refreshes in place at the bottom of ilm-launch's screen.
    terminal: true
    restart: on-failure
  # Team 7, player 3: the script's team_number and player_number.
  - command: ilm-gamecontroller
    args: [--team, "7", --player, "3", --listen-address, 127.0.0.1, --port, "3838"]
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
  # The simulator ends with the script (its duration: 108 s), the others at the run's end.
  - command: ilm-sim
    args: [--config, config/services/sim_game.yaml, --gamecontroller, "127.0.0.1:3838"]
    start_delay: 1.0
    may_exit: true
