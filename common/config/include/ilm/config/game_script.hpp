#pragma once
// A game script for the simulator (config/sim/games/*.yaml, the sim file's `game_script` key):
// what the GameController says and what the referees do to the simulated robot, at simulation
// times. ilm-sim turns it into the robot's true motion (sim::ScriptedMotion: carried to a
// re-entry pose while penalized, placed for a half, moved by hand without notice) and, with
// --gamecontroller, into the GameController's packets (sim::GameScriptPackets).
//
//   version: 18                  # RoboCupGameControlData version of the packets: 18 or 19
//   team_number: 7               # this robot's team, as the GameController numbers it
//   opponent_team_number: 12
//   player_number: 1             # this robot, 1..20
//   packet_rate: 2               # [Hz] packets per second (the GameController's 2)
//   half_duration: 600           # [s] secsRemaining counts down from this at each half's PLAYING
//   events:                      # in time order; each sets one or more of:
//     - {t: 0, state: initial}   # initial | ready | set | playing | finished
//     - {t: 20, penalize: pushing, put_back: {x: -2.25, y: 3.0, theta: -1.5708}}
//     - {t: 30, unpenalize: true}
//     - {t: 40, move: {x: 1.0, y: -1.0, theta: 2.0}}             # a kidnap: no packet changes
//     - {t: 60, state: initial, half: second, place: {x: -2.25, y: -3.0, theta: 1.5708}}
//
// `penalize` takes the GameController's penalty names in snake case (pushing, pick_up,
// motion_in_set, ...; game_script_penalties()); every penalty but motion_in_set carries the robot
// off, so it needs `put_back`: where the referee puts it down (it stands there until unpenalized).
// `place` puts the robot down where it stands still until the game lets it walk (READY or
// PLAYING); `move` puts it down wherever the game is. Poses are in the team's field frame (origin
// the centre spot, +x toward the goal the team attacks), metres and radians.
//
// Every problem throws ilm::ConfigError naming the file, the key (events[k].key) and the reason.

#include <optional>
#include <string>
#include <vector>

#include "ilm/config/config_error.hpp"
#include "ilm/core/game/game_reactions.hpp"
#include "ilm/core/model/pose2.hpp"

namespace ilm {

struct GameScriptEvent {
  double t = 0.0;  ///< [s] simulation time
  std::optional<GameState> state;
  std::optional<bool> first_half;
  /// The GameController's penalty code (1..11) that starts; 0 = none.
  int penalize = 0;
  std::optional<Pose2> put_back;  ///< where a carried robot is put down (penalize)
  bool unpenalize = false;
  std::optional<Pose2> place;  ///< put down by hand for a half (stands until READY or PLAYING)
  std::optional<Pose2> move;   ///< moved without notice
};

struct GameScript {
  int version = 18;
  int team_number = 1;
  int opponent_team_number = 2;
  int player_number = 1;
  double packet_rate = 2.0;             ///< [Hz]
  double half_duration = 600.0;         ///< [s]
  std::vector<GameScriptEvent> events;  ///< ascending t
};

/// The penalty names `penalize` accepts, index = the GameController's code (index 0: none).
const std::vector<std::string>& game_script_penalties();
/// The GameController's code of motion in SET, the penalty served in place.
inline constexpr int kMotionInSetPenalty = 2;

/// Reads and validates a game script file.
GameScript load_game_script(const std::string& path);

}  // namespace ilm
