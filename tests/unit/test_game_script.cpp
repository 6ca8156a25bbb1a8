// The simulator's game script (config/games/*.yaml): the file and its errors, the robot's true
// motion through penalties, placements and kidnaps (sim::ScriptedMotion), the GameController's
// packets of the script (sim::GameScriptPackets, decoded as ilm-gamecontroller decodes them), and
// the recoveries the monitor measures from the truth and the fused poses.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ilm/config/game_script.hpp"
#include "ilm/config/sim_config.hpp"
#include "ilm/core/evaluation/recoveries.hpp"
#include "ilm/sim/game_script_packets.hpp"
#include "ilm/sim/scripted_motion.hpp"
#include "ilm/sim/simulated_robot.hpp"
#include "temp_dir.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

using ::testing::HasSubstr;

const char* kScript = R"(version: 19
team_number: 7
opponent_team_number: 12
player_number: 3
events:
  - {t: 0, state: initial}
  - {t: 2, state: ready}
  - {t: 5, state: playing}
  - {t: 10, penalize: pushing, put_back: {x: -4.9, y: 4.5, theta: -1.5708}}
  - {t: 16, unpenalize: true}
  - {t: 30, move: {x: 1.0, y: -1.0, theta: 2.0}}
  - {t: 36, state: finished}
  - {t: 38, state: initial, half: second, place: {x: -3.5, y: -4.5, theta: 1.5708}}
  - {t: 40, state: playing}
)";

sim::Trajectory rectangle() {
  return sim::Trajectory::make(sim::TrajectoryShape::Rectangle, test::adult_map().dimensions(), {});
}

TEST(GameScript, ShippedScriptLoads) {
  const GameScript s = load_game_script(std::string(ILM_SOURCE_DIR) + "/config/games/sim_game.yaml");
  EXPECT_EQ(s.team_number, 7);
  EXPECT_EQ(s.player_number, 3);
  int penalties = 0, moves = 0, places = 0;
  for (const GameScriptEvent& e : s.events) {
    penalties += e.penalize != 0 ? 1 : 0;
    moves += e.move ? 1 : 0;
    places += e.place ? 1 : 0;
  }
  EXPECT_EQ(penalties, 2);
  EXPECT_EQ(moves, 2);
  EXPECT_EQ(places, 1);
  // The sim file that runs it finds it relative to itself.
  const SimConfig c = load_sim_config(std::string(ILM_SOURCE_DIR) + "/config/services/sim_game.yaml");
  EXPECT_EQ(load_game_script(c.game_script).events.size(), s.events.size());
}

struct BadScript {
  const char* name;
  const char* yaml;
  const char* key;
  const char* reason;
};
class GameScriptErrors : public ::testing::TestWithParam<BadScript> {};

TEST_P(GameScriptErrors, NameTheFileTheKeyAndTheReason) {
  const TempDir dir;
  const std::string path = dir.write("game.yaml", GetParam().yaml);
  try {
    load_game_script(path);
    FAIL() << "accepted " << GetParam().yaml;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), GetParam().key);
    EXPECT_THAT(e.what(), HasSubstr(GetParam().reason));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Keys, GameScriptErrors,
    ::testing::Values(
        BadScript{"NoEvents", "version: 18\n", "events", "is missing"},
        BadScript{"UnknownVersion", "version: 20\nevents: []\n", "version", "[18, 19]"},
        BadScript{"SameTeams", "team_number: 3\nopponent_team_number: 3\nevents: []\n",
                  "opponent_team_number", "different"},
        BadScript{"UnknownState", "events:\n  - {t: 0, state: kickoff}\n", "events[0].state",
                  "one of initial"},
        BadScript{"TimeGoesBack", "events:\n  - {t: 5, state: ready}\n  - {t: 3, state: set}\n",
                  "events[1].t", "not be earlier"},
        BadScript{"UnknownPenalty",
                  "events:\n  - {t: 1, penalize: tripping, put_back: {x: 0, y: 4.5, theta: 0}}\n",
                  "events[0].penalize", "pushing"},
        BadScript{"CarriedWithoutPutBack", "events:\n  - {t: 1, penalize: pushing}\n", "events[0].penalize",
                  "put_back"},
        BadScript{"InPlaceWithPutBack",
                  "events:\n  - {t: 1, penalize: motion_in_set, put_back: {x: 0, y: 4.5, theta: 0}}\n",
                  "events[0].put_back", "in place"},
        BadScript{"UnpenalizedWithoutPenalty", "events:\n  - {t: 1, unpenalize: true}\n",
                  "events[0].unpenalize", "not penalized"},
        BadScript{"PoseWithoutTheta", "events:\n  - {t: 1, move: {x: 1, y: 2}}\n", "events[0].move.theta",
                  "is missing"},
        BadScript{"EventDoesNothing", "events:\n  - {t: 1}\n", "events[0].t", "changes nothing"},
        BadScript{"UnknownEventKey", "events:\n  - {t: 1, teleport: {x: 1, y: 2, theta: 0}}\n",
                  "events[0].teleport", "unknown"}),
    [](const auto& info) { return std::string(info.param.name); });

GameScript script_from_text(const char* text) {
  const TempDir dir;
  return load_game_script(dir.write("game.yaml", text));
}

TEST(ScriptedMotion, CarriedPlacedAndKidnappedAsTheScriptSays) {
  const GameScript script = script_from_text(kScript);
  const sim::ScriptedMotion motion(rectangle(), script, 0.5, 1.0);
  // Before the robot may walk (INITIAL), it stands where the trajectory starts.
  EXPECT_POSE_NEAR(motion.at(1.0).pose, rectangle().at(0.0).pose, 1e-9, 1e-9);
  // Penalized: put down at the put-back pose and standing there, still, until unpenalized.
  for (const double t : {10.0, 13.0, 15.99}) {
    EXPECT_POSE_NEAR(motion.at(t).pose, (Pose2{-4.9, 4.5, -1.5708}), 1e-9, 1e-9);
    EXPECT_EQ(motion.at(t).velocity.v_forward, 0.0);
  }
  // Unpenalized: walks from there back to the trajectory, at no more than 1.5 times its speed,
  // and odometry (the velocities) integrates to that walk.
  Pose2 integrated = motion.at(16.0).pose;
  for (double t = 16.0; t < 30.0; t += 0.001) {
    const Odometry v = motion.at(t).velocity;
    EXPECT_LE(std::hypot(v.v_forward, v.v_side), 0.75 + 1e-9);
    integrated = integrated.compose(Pose2{v.v_forward * 0.001, v.v_side * 0.001, v.yaw_rate * 0.001});
  }
  EXPECT_POSE_NEAR(integrated, motion.at(30.0 - 1e-9).pose, 0.02, 0.01);
  EXPECT_POSE_NEAR(motion.at(29.9).pose, rectangle().at(29.9).pose, 1e-6, 1e-6);  // back on it
  // The kidnap: at the script's pose at once, walking on.
  EXPECT_POSE_NEAR(motion.at(30.0).pose, (Pose2{1.0, -1.0, 2.0}), 1e-9, 1e-9);
  EXPECT_GT(std::hypot(motion.at(30.5).velocity.v_forward, motion.at(30.5).velocity.v_side), 0.1);
  // FINISHED: stands; the second half's placement: stands there until PLAYING, then walks.
  EXPECT_POSE_NEAR(motion.at(37.0).pose, motion.at(36.0).pose, 1e-9, 1e-9);
  EXPECT_POSE_NEAR(motion.at(39.9).pose, (Pose2{-3.5, -4.5, 1.5708}), 1e-9, 1e-9);
  EXPECT_GT(position_distance(motion.at(42.0).pose, Pose2{-3.5, -4.5, 1.5708}), 0.3);
}

TEST(ScriptedMotion, WithoutEventsItIsTheTrajectory) {
  const sim::ScriptedMotion motion(rectangle(), GameScript{}, 0.5, 1.0);
  for (double t = 0.0; t < 60.0; t += 0.37) EXPECT_POSE_NEAR(motion.at(t).pose, rectangle().at(t).pose, 0, 0);
}

TEST(GameScriptPackets, DecodeToTheScriptsStateWithTheSidesSwappedInTheSecondHalf) {
  const sim::GameScriptPackets packets(script_from_text(kScript));
  const auto decoded_at = [&](double t) {
    const std::vector<std::uint8_t> bytes = gamecontroller::encode(packets.at(t, 9));
    EXPECT_EQ(bytes.size(), gamecontroller::packet_size(19));
    const gamecontroller::Decoded d = gamecontroller::decode(bytes);
    EXPECT_TRUE(d.data.has_value()) << d.detail;
    return *d.data;
  };
  const auto own = [](const gamecontroller::GameControlData& d) {
    return *gamecontroller::find_own(d, 7, 3);
  };
  EXPECT_EQ(decoded_at(1.0).state, gamecontroller::GameState::kInitial);
  EXPECT_EQ(decoded_at(6.0).state, gamecontroller::GameState::kPlaying);
  EXPECT_EQ(decoded_at(6.0).packet_number, 9);
  EXPECT_EQ(own(decoded_at(6.0)).team_index, 0);
  EXPECT_EQ(own(decoded_at(6.0)).robot->penalty, gamecontroller::Penalty::kNone);
  const gamecontroller::GameControlData penalized = decoded_at(12.5);
  EXPECT_EQ(own(penalized).robot->penalty, gamecontroller::Penalty::kPushing);
  EXPECT_EQ(own(penalized).robot->secs_till_unpenalised, 4);  // unpenalized at 16
  EXPECT_EQ(decoded_at(12.5).secs_remaining, 600 - 7);        // PLAYING from 5
  EXPECT_EQ(own(decoded_at(16.5)).robot->penalty, gamecontroller::Penalty::kNone);
  // The kidnap is no packet change (but the clock's).
  gamecontroller::GameControlData before = decoded_at(29.9), after = decoded_at(30.1);
  before.secs_remaining = after.secs_remaining = 0;
  EXPECT_EQ(gamecontroller::encode(before), gamecontroller::encode(after));
  const gamecontroller::GameControlData second = decoded_at(41.0);
  EXPECT_FALSE(second.first_half);
  EXPECT_EQ(second.state, gamecontroller::GameState::kPlaying);
  EXPECT_EQ(own(second).team_index, 1);
  EXPECT_EQ(second.secs_remaining, 600 - 1);  // the second half's clock, from its PLAYING at 40
}

TEST(SimulatedRobot, TheGameScriptMovesTheTruthNotTheOdometry) {
  const TempDir dir;
  SimConfig c;
  c.game_script = dir.write("game.yaml", kScript);
  c.odometry_noise = 0.0;
  sim::SimulatedRobot robot(test::adult_map(), c);
  Pose2 before, after;
  while (robot.next_ns() <= 30'000'000'000LL) {
    const sim::SimulatedInstant i = robot.next();
    if (!i.odometry) continue;
    if (i.t_ns == 29'990'000'000LL) before = i.truth.pose;
    if (i.t_ns == 30'000'000'000LL) after = i.truth.pose;
  }
  EXPECT_POSE_NEAR(after, (Pose2{1.0, -1.0, 2.0}), 1e-9, 1e-9);
  EXPECT_GT(position_distance(before, after), 1.0);
}

std::map<std::int64_t, Pose2> track(double t0, double t1, const Pose2& pose) {
  std::map<std::int64_t, Pose2> out;
  for (std::int64_t ms = std::llround(t0 * 1000); ms < std::llround(t1 * 1000); ms += 10) out[ms] = pose;
  return out;
}

TEST(Recoveries, TimeToStayWithinToleranceAndTheMirror) {
  const Pose2 a{-2.0, 1.0, 0.3}, b{-1.0, -2.5, 1.0};  // a is nearer b than b's mirror
  std::map<std::int64_t, Pose2> truth = track(0.0, 10.0, a);
  truth.merge(track(10.0, 20.0, b));
  // Fused: right until the kidnap at 10, the mirror of b for 1 s, off by 0.6 m for 0.5 s, back at 11.5.
  std::map<std::int64_t, Pose2> fused = track(0.0, 10.0, a);
  fused.merge(track(10.0, 11.0, mirrored_through_centre(b)));
  fused.merge(track(11.0, 11.5, Pose2{b.x + 0.6, b.y, b.theta}));
  fused.merge(track(11.5, 20.0, Pose2{b.x + 0.1, b.y, b.theta + 0.05}));
  EXPECT_EQ(find_truth_jumps(truth), std::vector<double>{10.0});
  const std::vector<Recovery> r =
      measure_recoveries(truth, fused, {{10.0, RecoveryEventKind::Kidnapped}}, /*interruptions=*/{});
  ASSERT_EQ(r.size(), 1u);
  ASSERT_TRUE(r[0].recovered_after.has_value());
  EXPECT_NEAR(*r[0].recovered_after, 1.5, 1e-9);
  EXPECT_TRUE(r[0].mirror_taken);
  // A window cut at an interruption before the fused pose is back: not recovered, no mirror after it.
  const std::vector<Recovery> cut =
      measure_recoveries(truth, fused, {{10.0, RecoveryEventKind::Kidnapped}}, {11.2});
  EXPECT_FALSE(cut[0].recovered_after.has_value());
  EXPECT_NEAR(cut[0].window_end, 11.2, 1e-9);
  // Back at 11.5, then the heading lags 15 degrees for 0.2 s (a corner): still back at 11.5; for
  // a whole second: back only after it.
  const auto with_lag = [&](double from, double to) {
    std::map<std::int64_t, Pose2> f = fused;
    for (std::int64_t ms = std::llround(from * 1000); ms < std::llround(to * 1000); ms += 10)
      f[ms] = Pose2{b.x, b.y, b.theta + 15.0 * M_PI / 180.0};
    return measure_recoveries(truth, f, {{10.0, RecoveryEventKind::Kidnapped}})[0];
  };
  EXPECT_NEAR(*with_lag(15.0, 15.2).recovered_after, 1.5, 1e-9);
  EXPECT_NEAR(*with_lag(15.0, 16.0).recovered_after, 6.0, 1e-9);
  // Never within tolerance after the event: not recovered.
  const std::vector<Recovery> never =
      measure_recoveries(truth, track(0.0, 20.0, a), {{10.0, RecoveryEventKind::Kidnapped}});
  EXPECT_FALSE(never[0].recovered_after.has_value());
  EXPECT_FALSE(never[0].mirror_taken);
}

}  // namespace
}  // namespace ilm
