// What the game tells localization (ilm/core/game): the GameController's states and penalties as
// reactions, the rules' placements as hypotheses, and a tracker put back on its own half that
// finds the true pose where the field's symmetry offers the mirror.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "ilm/core/game/game_placements.hpp"
#include "ilm/core/game/game_reactions.hpp"
#include "ilm/core/tracking/tracker.hpp"
#include "ilm/sim/camera.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

using test::adult_map;

GameView view(GameState state, bool penalized = false) {
  GameView v;
  v.state = state;
  v.penalized = penalized;
  return v;
}

TEST(GameReactions, TheFirstInitialPlacesTheRobotOnItsTouchLinesAndPlayDoesNothing) {
  GameReactions r;
  EXPECT_EQ(r.update(view(GameState::Initial)), GameReaction::StartPoses);
  EXPECT_EQ(r.update(view(GameState::Initial)), GameReaction::None);  // once, at the change
  EXPECT_EQ(r.update(view(GameState::Ready)), GameReaction::None);
  EXPECT_EQ(r.update(view(GameState::Set)), GameReaction::None);
  EXPECT_EQ(r.update(view(GameState::Playing)), GameReaction::None);
}

TEST(GameReactions, ListeningFromTheMiddleOfAGameChangesNothing) {
  GameReactions r;
  EXPECT_EQ(r.update(view(GameState::Playing)), GameReaction::None);
  EXPECT_EQ(r.update(view(GameState::Ready)), GameReaction::None);
}

TEST(GameReactions, APenaltyHoldsUntilUnpenalizedThenTheReentryPoses) {
  GameReactions r;
  r.update(view(GameState::Playing));
  EXPECT_EQ(r.update(view(GameState::Playing, true)), GameReaction::Hold);
  EXPECT_TRUE(r.holding());
  EXPECT_EQ(r.update(view(GameState::Playing, true)), GameReaction::None);
  EXPECT_EQ(r.update(view(GameState::Ready, true)), GameReaction::None);  // a goal while penalized
  EXPECT_EQ(r.update(view(GameState::Playing, false)), GameReaction::ReentryPoses);
  EXPECT_FALSE(r.holding());
  EXPECT_EQ(r.update(view(GameState::Playing, false)), GameReaction::None);
}

TEST(GameReactions, MotionInSetIsServedInPlace) {
  GameReactions r;
  r.update(view(GameState::Set));
  GameView in_place = view(GameState::Set, true);
  in_place.penalty_in_place = true;
  EXPECT_EQ(r.update(in_place), GameReaction::None);
  EXPECT_EQ(r.update(view(GameState::Playing)), GameReaction::None);
}

TEST(GameReactions, TheSecondHalfStartsFromTheTouchLinesAgain) {
  GameReactions r;
  r.update(view(GameState::Initial));
  r.update(view(GameState::Playing));
  r.update(view(GameState::Finished));
  GameView second = view(GameState::Initial);
  second.first_half = false;
  EXPECT_EQ(r.update(second), GameReaction::StartPoses);
}

TEST(GameReactions, EachShootoutShotStartsAtTheStrikersOrTheKeepersPose) {
  GameReactions r;
  GameView shot = view(GameState::Set);
  shot.phase = GamePhase::PenaltyShootout;
  shot.our_shot = true;
  EXPECT_EQ(r.update(view(GameState::Finished)), GameReaction::None);
  EXPECT_EQ(r.update(shot), GameReaction::ShootoutStriker);
  shot.state = GameState::Playing;
  EXPECT_EQ(r.update(shot), GameReaction::None);
  shot.state = GameState::Set;
  shot.our_shot = false;
  EXPECT_EQ(r.update(shot), GameReaction::ShootoutKeeper);
}

TEST(GamePlacements, ReentryHypothesesAreOnTheOwnHalfsTouchLinesFacingTheField) {
  const FieldDimensions dims;
  const std::vector<Pose2> poses = reentry_hypotheses(dims, default_placements(dims));
  ASSERT_EQ(poses.size(), 2u * 3u * 3u);  // both lines, 3 points along each, 3 headings
  int left = 0;
  for (const Pose2& p : poses) {
    EXPECT_LE(p.x, 0.0);
    EXPECT_GE(p.x, -dims.field_length / 2.0);
    EXPECT_DOUBLE_EQ(std::abs(p.y), dims.field_width / 2.0);
    EXPECT_LT(std::sin(p.theta) * p.y, 0.0) << "facing out of the field";
    left += p.y > 0.0;
  }
  EXPECT_EQ(left, 9);
}

std::vector<Observation> noiseless_frame(const Pose2& pose) {
  std::mt19937 rng(3);
  sim::DetectionNoise n;
  n.position_noise = 0.0;
  return sim::observations_of(sim::observe(adult_map(), pose, sim::CameraModel{}, n, rng));
}

/// A robot tracked deep in the opponent's half is penalized and put back on its own touch line.
/// The mirror of where it stands is nearer its last pose, which is what an unaided relocalization
/// prefers; placed by the game, the tracker takes the own half's pose.
TEST(GamePlacements, ATrackerPutBackAfterAPenaltyTakesTheOwnHalfNotTheMirror) {
  const FieldDimensions dims = adult_map().dimensions();
  const std::vector<Pose2> reentry = reentry_hypotheses(dims, default_placements(dims));
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> along(-0.8, 0.8), turn(-0.3, 0.3);
  int placed = 0, mirrored = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Tracker tracker(adult_map(), IlmConfig{}, TrackerConfig{});
    const double side = trial % 2 ? 1.0 : -1.0;
    const Pose2 truth{-4.9 + along(rng), side * 4.5, -side * M_PI / 2.0 + turn(rng)};
    const Pose2 mirror{-truth.x, -truth.y, wrap_angle(truth.theta + M_PI)};
    tracker.set_pose({mirror.x + 1.0, mirror.y * 0.5, mirror.theta}, 0.0);  // playing there
    tracker.hold();
    const auto frame = noiseless_frame(truth);
    if (frame.size() <= 5) continue;  // global localization needs more than five landmarks
    EXPECT_FALSE(tracker.update(0.5, frame).accepted) << "a held tracker used a frame";
    tracker.place(reentry, /*own_half_only=*/true);
    const TrackUpdate& u = tracker.update(10.0, frame);
    ASSERT_TRUE(u.accepted) << "trial " << trial << ": " << to_string(u.result.status);
    EXPECT_POSE_NEAR(u.result.pose, truth, 1e-6, 1e-6);
    ++placed;
    // Without the game: the tracker rejects the frames until it is lost, and its whole-field search
    // keeps the candidate nearer the last pose, the mirror.
    Tracker unaided(adult_map(), IlmConfig{}, TrackerConfig{});
    unaided.set_pose({mirror.x + 1.0, mirror.y * 0.5, mirror.theta}, 0.0);
    for (int k = 0; k < 20; ++k) unaided.update(10.0 + 0.05 * k, frame);
    ASSERT_TRUE(unaided.pose().has_value());
    mirrored += position_distance(*unaided.pose(), mirror) < 0.1;
  }
  EXPECT_GE(placed, 10);
  std::printf("placed by the game: %d of %d true; unaided: %d at the mirror\n", placed, placed, mirrored);
  EXPECT_GT(mirrored, 0) << "the case does not need the game";
}

TEST(GamePlacements, AShootoutStrikerStartsFromItsPose) {
  const FieldDimensions dims = adult_map().dimensions();
  const GamePlacements placements = default_placements(dims);
  const Pose2 truth{placements.shootout_striker.x - 0.3, 0.2, 0.15};
  const auto frame = noiseless_frame(truth);
  ASSERT_GT(frame.size(), 5u);
  Tracker tracker(adult_map(), IlmConfig{}, TrackerConfig{});
  tracker.place(hypotheses_around(placements.shootout_striker), /*own_half_only=*/false);
  const TrackUpdate& u = tracker.update(1.0, frame);
  ASSERT_TRUE(u.accepted) << to_string(u.result.status);
  EXPECT_POSE_NEAR(u.result.pose, truth, 1e-6, 1e-6);
}

}  // namespace
}  // namespace ilm
