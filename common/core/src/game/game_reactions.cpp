#include "ilm/core/game/game_reactions.hpp"

namespace ilm {

const char* to_string(GameReaction reaction) {
  switch (reaction) {
    case GameReaction::None:
      return "none";
    case GameReaction::Hold:
      return "hold";
    case GameReaction::StartPoses:
      return "start_poses";
    case GameReaction::ReentryPoses:
      return "reentry_poses";
    case GameReaction::ShootoutStriker:
      return "shootout_striker";
    case GameReaction::ShootoutKeeper:
      return "shootout_keeper";
  }
  return "unknown";
}

GameReaction GameReactions::update(const GameView& view) {
  const std::optional<GameView> before = last_;
  last_ = view;
  const bool carried = view.penalized && !view.penalty_in_place;
  if (carried) {
    if (holding_) return GameReaction::None;
    holding_ = true;
    return GameReaction::Hold;
  }
  if (holding_) {  // unpenalized: put back on the own half's touch line
    holding_ = false;
    return GameReaction::ReentryPoses;
  }
  if (!before) {
    // The first packet heard: only INITIAL says where the robot stands (a robot that starts
    // listening in the middle of the game keeps whatever it localized from).
    return view.state == GameState::Initial && view.phase != GamePhase::PenaltyShootout
               ? GameReaction::StartPoses
               : GameReaction::None;
  }
  const bool new_state = view.state != before->state;
  if (view.phase == GamePhase::PenaltyShootout) {
    // Each shot begins with SET (the robots placed by hand at their shoot-out positions).
    const bool shot_starts = view.state == GameState::Set &&
                             (new_state || before->phase != view.phase || before->our_shot != view.our_shot);
    if (shot_starts) return view.our_shot ? GameReaction::ShootoutStriker : GameReaction::ShootoutKeeper;
    return GameReaction::None;
  }
  // INITIAL again (the second half, an overtime's half): the robots start from their touch lines.
  if (view.state == GameState::Initial && (new_state || view.first_half != before->first_half))
    return GameReaction::StartPoses;
  return GameReaction::None;
}

}  // namespace ilm
