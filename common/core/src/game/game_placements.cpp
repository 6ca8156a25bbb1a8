#include "ilm/core/game/game_placements.hpp"

#include <algorithm>
#include <cmath>

namespace ilm {

GamePlacements default_placements(const FieldDimensions& dims) {
  const double half = dims.field_length / 2.0;
  GamePlacements p;
  p.reentry_x = {-(half - dims.penalty_mark_distance)};
  // The ball on the penalty mark in front of the goal attacked; the striker a metre behind it.
  p.shootout_striker = {half - dims.penalty_mark_distance - 1.0, 0.0, 0.0};
  p.shootout_goalkeeper = {-half, 0.0, 0.0};
  return p;
}

std::vector<Pose2> reentry_hypotheses(const FieldDimensions& dims, const GamePlacements& placements,
                                      const PlacementSpread& spread) {
  const double half = dims.field_length / 2.0, touch = dims.field_width / 2.0;
  std::vector<Pose2> poses;
  for (const double x0 : placements.reentry_x)
    for (const double dx : spread.along_line) {
      const double x = std::clamp(x0 + dx, -half, 0.0);  // never into the opponent's half
      for (const double dh : spread.heading) {
        poses.push_back({x, touch, wrap_angle(-M_PI / 2.0 + dh)});  // left touch line, facing right
        poses.push_back({x, -touch, wrap_angle(M_PI / 2.0 + dh)});  // right touch line, facing left
      }
    }
  return poses;
}

std::vector<Pose2> hypotheses_around(const Pose2& pose, const PlacementSpread& spread) {
  std::vector<Pose2> poses;
  for (const double dh : spread.heading) poses.push_back({pose.x, pose.y, wrap_angle(pose.theta + dh)});
  return poses;
}

std::optional<Placement> placement_for(GameReaction reaction, const FieldDimensions& dims,
                                       const GamePlacements& placements) {
  Placement p;
  switch (reaction) {
    case GameReaction::None:
      return std::nullopt;
    case GameReaction::Hold:
      p.hold = true;
      return p;
    case GameReaction::StartPoses:
      return p;  // the tracker's start hypotheses (GlobalLocalizerConfig), own half
    case GameReaction::ReentryPoses:
      p.hypotheses = reentry_hypotheses(dims, placements);
      return p;
    case GameReaction::ShootoutStriker:
      p.hypotheses = hypotheses_around(placements.shootout_striker);
      p.own_half_only = false;  // the striker stands in the opponent's half
      return p;
    case GameReaction::ShootoutKeeper:
      p.hypotheses = hypotheses_around(placements.shootout_goalkeeper);
      return p;
  }
  return std::nullopt;
}

}  // namespace ilm
