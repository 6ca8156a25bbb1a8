# The GameController bridge on the robot (docs/services.md, "ilm-gamecontroller"; README, "A real
# GameController"): optional, run beside config/deploy/robot.yaml, with the same DDS setup:
#   ILM_DDS_ADDRESS=<robot IP> ILM_DDS_PEERS=<laptop IP> build/release/tools/ilm-launch config/deploy/robot_gamecontroller.yaml
# It publishes game_state for robot1 and sends the GameController a return packet with the fused
# pose once a second. As shipped it listens on 127.0.0.1 only (this project's sockets stay on the
# machine unless told otherwise), so it hears a GameController (or a test) on the robot itself.
# On a field the GameController broadcasts to UDP 3838: change --listen-address to 0.0.0.0, and
# --team / --player to the team number the GameController shows and the robot's player number.
# Return packets go to port 3939 of the address the GameController's packets come from
# (--return-address, --return-port to change either). Keys as in config/deploy/sim.yaml.
name: robot_gamecontroller
domain: 0
duration: 0
dds_profiles: config/dds/two_host.xml
processes:
  - command: ilm-gamecontroller
    description: GameController bridge (GameController packets -> game_state; fused pose -> return packets)
    args: [--team, "7", --player, "3", --listen-address, 127.0.0.1, --port, "3838", --return-port, "3939",
           --silence-timeout, "2"]
    restart: on-failure
