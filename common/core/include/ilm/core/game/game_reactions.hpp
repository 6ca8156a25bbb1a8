#pragma once
// What the game tells localization, as a small state machine over what the
// GameController says (RoboCupGameControlData: state, game phase, this robot's penalty). It knows
// nothing of packets or DDS: a service turns its game_state samples into GameView and gives the
// reaction to its tracker (the solver) or its filter (fusion).
//
// - INITIAL at the start of each half: the robot stands on its own half's touch lines; global
//   localization tries exactly the start poses.
// - A penalty other than one served in place (motion in SET): the robot is picked up and carried;
//   localization holds the pose while it is penalized, and on unpenalize relocalizes from the
//   re-entry poses of its own half, never from the mirror half.
// - Penalty shoot-out: each shot starts at the striker's or the goalkeeper's pose.
// Without a GameController nothing changes: no view, no reaction.

#include <optional>

namespace ilm {

enum class GameState { Initial, Ready, Set, Playing, Finished };
enum class GamePhase { Normal, PenaltyShootout, Overtime, Timeout };

/// One GameController packet as it concerns this robot.
struct GameView {
  GameState state = GameState::Initial;
  GamePhase phase = GamePhase::Normal;
  bool first_half = true;
  bool penalized = false;
  /// A penalty served where the robot stands (motion in SET): it is not carried.
  bool penalty_in_place = false;
  /// Penalty shoot-out: our team takes this shot (the robot is the striker), else it keeps goal.
  bool our_shot = false;
};

enum class GameReaction {
  None,             ///< nothing changes
  Hold,             ///< penalized and carried: hold the pose, use no frame
  StartPoses,       ///< start of a half: localize from the own half's touch lines
  ReentryPoses,     ///< unpenalized: localize from the re-entry poses, own half only
  ShootoutStriker,  ///< a shoot-out shot starts: the striker's pose
  ShootoutKeeper,   ///< a shoot-out shot starts: the goalkeeper's pose
};
const char* to_string(GameReaction reaction);

class GameReactions {
 public:
  /// The reaction to the newest view: each is given once, at the change that calls for it.
  GameReaction update(const GameView& view);
  /// True from a Hold until the next placement.
  bool holding() const { return holding_; }

 private:
  std::optional<GameView> last_;
  bool holding_ = false;
};

}  // namespace ilm
