# A game for the simulator (ilm::GameScript, common/config/include/ilm/config/game_script.hpp),
# read through the sim file's `game_script` key (config/services/sim_game.yaml) and run by
# config/deploy/sim_game.yaml: two halves, two penalties, two kidnaps. ilm-sim moves the robot as
# the referees would and, with --gamecontroller, sends the GameController's packets of it.
#
# Keys: version (18 or 19), team_number, opponent_team_number, player_number (1..20), packet_rate
# [Hz], half_duration [s], events (in time order): t [s] and one or more of
#   state: initial | ready | set | playing | finished
#   half: first | second               (the sides swap in the packets: find your team by number)
#   penalize: <penalty> + put_back: {x, y, theta}   (carried off and put down there; the names are
#            the GameController's in snake case: pushing, pick_up, ... motion_in_set is served in
#            place and takes no put_back)
#   unpenalize: true
#   place: {x, y, theta}   put down by hand for a half: stands until READY or PLAYING
#   move: {x, y, theta}    moved without notice (a kidnap): no packet changes
# Poses in the team's field frame: origin the centre spot, +x toward the goal the team attacks,
# own half x < 0; metres and radians. The AdultSize re-entry points are on the line through the
# own penalty mark (x = -4.9) on both touch lines (y = +-4.5), facing into the field.
version: 18
team_number: 7
opponent_team_number: 12
player_number: 3
packet_rate: 2
half_duration: 600
events:
  - {t: 0, state: initial, half: first}
  - {t: 2, state: ready}
  - {t: 6, state: set}
  - {t: 7, state: playing}
  # Pushing: carried off, put back on the left touch line, by hand: 0.4 m from the re-entry point,
  # turned by 0.2 rad.
  - {t: 18, penalize: pushing, put_back: {x: -4.5, y: 4.45, theta: -1.37}}
  - {t: 26, unpenalize: true}
  # Pushed by an opponent: at about (4.4, 1.0) facing 1.1 rad, it lands 1.2 m away, turned by
  # 0.5 rad.
  - {t: 40, move: {x: 3.2, y: 0.6, theta: 0.6}}
  - {t: 52, state: finished}
  # Half-time: the robot is put down on its own half's right touch line for the second half, not
  # quite where the first half started.
  - {t: 55, state: initial, half: second, place: {x: -3.2, y: -4.45, theta: 1.45}}
  - {t: 57, state: ready}
  - {t: 61, state: set}
  - {t: 62, state: playing}
  # Picked up (pick-up penalty), put back on the right touch line 0.6 m behind the re-entry
  # point, turned by 0.3 rad.
  - {t: 72, penalize: pick_up, put_back: {x: -5.5, y: -4.4, theta: 1.87}}
  - {t: 80, unpenalize: true}
  # Carried by hand: at about (-1.3, -2.0) facing +x, it is put down 1.9 m away facing -2.5 rad.
  - {t: 92, move: {x: 0.5, y: -2.6, theta: -2.5}}
  - {t: 105, state: finished}
