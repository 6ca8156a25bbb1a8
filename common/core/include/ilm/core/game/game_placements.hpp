#pragma once
// Where the rules of the RoboCup Humanoid League put a robot, in the team's field frame (origin
// the centre spot, +x toward the goal the team attacks, own half x < 0): the poses that global
// localization tries when the game says where the robot is (game_reactions.hpp). The field is
// point-symmetric, so a search over the whole field cannot tell a pose from its mirror; the game
// can: a robot put back after a penalty is on its own half, facing into the field.

#include <optional>
#include <vector>

#include "ilm/core/game/game_reactions.hpp"
#include "ilm/core/model/field_map.hpp"
#include "ilm/core/model/pose2.hpp"

namespace ilm {

struct GamePlacements {
  /// [m] x of the points on the own half's touch lines where a penalized robot is put back (both
  /// touch lines, facing into the field). Default: the line through the own penalty mark.
  std::vector<double> reentry_x;
  /// Penalty shoot-out: the striker behind the ball on the penalty mark of the goal it attacks,
  /// and the goalkeeper on its own goal line, both facing +x.
  Pose2 shootout_striker;
  Pose2 shootout_goalkeeper;
};

/// The defaults above for a field of these dimensions.
GamePlacements default_placements(const FieldDimensions& dims);

/// How far a placement may be from where the robot really stands: the referee's hand and the
/// robot's own first steps. Hypotheses are spread over this so that the solver (which converges
/// from a guess within about a metre) starts near the truth from one of them.
struct PlacementSpread {
  std::vector<double> along_line = {-1.0, 0.0, 1.0};  ///< [m] offsets along the touch line
  std::vector<double> heading = {-0.4, 0.0, 0.4};     ///< [rad] offsets from facing the field
};

/// Re-entry hypotheses: every reentry_x (plus the spread, kept inside the own half) on both touch
/// lines, facing into the field (-pi/2 on the left touch line y = +width/2, +pi/2 on the right).
std::vector<Pose2> reentry_hypotheses(const FieldDimensions& dims, const GamePlacements& placements,
                                      const PlacementSpread& spread = {});

/// Hypotheses around one known pose (a shoot-out's): the pose and its heading spread.
std::vector<Pose2> hypotheses_around(const Pose2& pose, const PlacementSpread& spread = {});

/// What a game reaction asks of a localizer (Tracker::hold / Tracker::place).
struct Placement {
  bool hold = false;              ///< GameReaction::Hold: use no frame until the next placement
  std::vector<Pose2> hypotheses;  ///< empty: the tracker's own start hypotheses (start of a half)
  bool own_half_only = true;      ///< no solution beyond the own half (not for the striker)
};
/// The placement of `reaction` on this field; nullopt for GameReaction::None.
std::optional<Placement> placement_for(GameReaction reaction, const FieldDimensions& dims,
                                       const GamePlacements& placements);

}  // namespace ilm
