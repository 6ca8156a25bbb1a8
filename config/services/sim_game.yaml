# ilm-sim in a scripted game (config/deploy/sim_game.yaml): config/services/sim.yaml's settings
# (see there for every key) with the game script config/games/sim_game.yaml, which penalizes,
# places and kidnaps the robot and says what the GameController's packets say (ilm-sim
# --gamecontroller sends them). The run ends with the script's last state, FINISHED at 105 s.
shape: rectangle
duration: 108
game_script: ../games/sim_game.yaml
