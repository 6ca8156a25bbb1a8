// ilm-gamecontroller's logic without DDS or sockets (services/ilm-gamecontroller/gamecontroller_app):
// a GameController packet becomes this robot's view of the game whichever side its team is on, a
// change is told apart from the clock running down, silence is reported without touching the game,
// malformed datagrams and other teams' packets are counted apart, and the return packet carries the
// fused pose in mm and rad, only once there is an address to send it to.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "gamecontroller_app.hpp"

namespace ilm {
namespace {

namespace gc = gamecontroller;

constexpr std::uint32_t kController = 0x0A000001;  // 10.0.0.1

GameControllerAppConfig config_team(int team, int player) {
  GameControllerAppConfig c;
  c.team_number = team;
  c.player_number = player;
  c.silence_timeout = 2.0;
  c.publish_period = 1.0;
  c.return_period = 1.0;
  return c;
}

/// A PLAYING packet: team 7 on side `own_side` against team 12, our player 3 penalized for pushing
/// with 25 s left; team 7 kicks off, score 2:1.
gc::GameControlData game(std::uint8_t version, int own_side) {
  gc::GameControlData d;
  d.version = version;
  d.packet_number = 9;
  d.state = gc::GameState::kPlaying;
  d.phase = gc::GamePhase::kNormal;
  d.set_play = gc::SetPlay::kCornerKick;
  d.first_half = false;
  d.kicking_team = 7;
  d.secs_remaining = 300;
  d.secondary_time = 10;
  gc::TeamInfo& own = d.teams[static_cast<std::size_t>(own_side)];
  gc::TeamInfo& other = d.teams[static_cast<std::size_t>(1 - own_side)];
  own.team_number = 7;
  own.score = 2;
  own.players[2] = {gc::Penalty::kPushing, 25, 1, 2};
  other.team_number = 12;
  other.score = 1;
  other.players[2] = {gc::Penalty::kPickUp, 10, 0, 0};  // the opponents' player 3: not us
  return d;
}

DatagramResult feed(GameControllerApp& app, const gc::GameControlData& d, double now) {
  const std::vector<std::uint8_t> bytes = gc::encode(d);
  return app.on_datagram(bytes.data(), bytes.size(), kController, now);
}

TEST(GameControllerApp, PacketBecomesThisRobotsViewOnEitherSideInBothVersions) {
  for (const std::uint8_t version : {std::uint8_t{18}, std::uint8_t{19}}) {
    for (const int side : {0, 1}) {
      GameControllerApp app(config_team(7, 3));
      const DatagramResult r = feed(app, game(version, side), 10.0);
      ASSERT_EQ(r.outcome, DatagramOutcome::kTaken) << "version " << int(version) << " side " << side;
      EXPECT_TRUE(r.changed);
      const GameControllerView& v = app.view();
      EXPECT_TRUE(v.heard);
      EXPECT_TRUE(v.alive);
      EXPECT_EQ(v.version, version);
      EXPECT_EQ(v.packet_number, 9);
      EXPECT_EQ(v.state, gc::GameState::kPlaying);
      EXPECT_EQ(v.set_play, gc::SetPlay::kCornerKick);
      EXPECT_FALSE(v.first_half);
      EXPECT_TRUE(v.our_kick_off);
      EXPECT_EQ(v.secs_remaining, 300);
      EXPECT_EQ(v.team_index, side);
      EXPECT_EQ(v.opponent_team_number, 12);
      EXPECT_EQ(v.own_score, 2);
      EXPECT_EQ(v.opponent_score, 1);
      EXPECT_TRUE(v.penalized());
      EXPECT_EQ(v.robot.penalty, gc::Penalty::kPushing);
      EXPECT_EQ(v.robot.secs_till_unpenalised, 25);
      EXPECT_EQ(v.robot.warnings, version == 19 ? 1 : 0);
      EXPECT_EQ(v.robot.cautions, version == 19 ? 2 : 0);
      EXPECT_DOUBLE_EQ(v.packet_age(10.5), 0.5);
    }
  }
}

TEST(GameControllerApp, TheOpponentsSeeTheirOwnEntryAndKickOff) {
  GameControllerApp app(config_team(12, 3));
  ASSERT_EQ(feed(app, game(19, 1), 1.0).outcome, DatagramOutcome::kTaken);
  EXPECT_EQ(app.view().robot.penalty, gc::Penalty::kPickUp);
  EXPECT_FALSE(app.view().our_kick_off);
  EXPECT_EQ(app.view().own_score, 1);
  EXPECT_EQ(app.view().opponent_score, 2);
  EXPECT_EQ(app.view().team_index, 0);
}

TEST(GameControllerApp, TheClockRunningDownIsNoChangeButAPenaltyOrStateIs) {
  GameControllerApp app(config_team(7, 3));
  gc::GameControlData d = game(18, 0);
  ASSERT_TRUE(feed(app, d, 1.0).changed);
  d.packet_number = 10;
  d.secs_remaining = 299;
  d.teams[0].players[2].secs_till_unpenalised = 24;
  EXPECT_FALSE(feed(app, d, 1.5).changed) << "the clock and the packet number are not changes";
  EXPECT_EQ(app.view().secs_remaining, 299) << "but the view has them";
  EXPECT_EQ(app.view().robot.secs_till_unpenalised, 24);
  d.teams[0].players[2] = {gc::Penalty::kNone, 0, 0, 0};
  EXPECT_TRUE(feed(app, d, 2.0).changed) << "unpenalized";
  EXPECT_FALSE(app.view().penalized());
  d.state = gc::GameState::kFinished;
  EXPECT_TRUE(feed(app, d, 2.5).changed);
  d.teams[1].score = 2;
  EXPECT_TRUE(feed(app, d, 3.0).changed) << "the opponents scored";
}

TEST(GameControllerApp, SilenceIsReportedOnceAndKeepsTheLastState) {
  GameControllerAppConfig c = config_team(7, 3);
  c.publish_period = 10.0;  // only silence makes a sample due here
  GameControllerApp app(c);
  EXPECT_TRUE(app.tick(0.0)) << "the first game_state (nothing heard yet) is due at once";
  app.published(0.0);
  EXPECT_FALSE(app.tick(0.5));
  EXPECT_FALSE(app.view().alive);
  EXPECT_EQ(app.liveness(0.5), "no GameController packet for team 7 yet");
  feed(app, game(18, 0), 1.0);
  app.published(1.0);
  EXPECT_FALSE(app.tick(2.9)) << "1.9 s of silence is within the 2 s timeout";
  EXPECT_TRUE(app.view().alive);
  EXPECT_TRUE(app.tick(3.1)) << "2.1 s of silence: reported at once";
  EXPECT_FALSE(app.view().alive);
  EXPECT_TRUE(app.view().heard);
  EXPECT_EQ(app.view().state, gc::GameState::kPlaying) << "silence is no change of the game";
  EXPECT_TRUE(app.view().penalized());
  EXPECT_EQ(app.liveness(3.1), "GameController silent for 2.1 s");
  app.published(3.1);
  EXPECT_FALSE(app.tick(3.5)) << "reported once, then with the period";
  EXPECT_TRUE(app.tick(13.2));
  // It speaks again: alive, a change.
  EXPECT_TRUE(feed(app, game(18, 0), 14.0).changed);
  EXPECT_TRUE(app.view().alive);
}

TEST(GameControllerApp, GameStateIsDueOncePerPeriodWhileNothingChanges) {
  GameControllerApp app(config_team(7, 3));
  feed(app, game(18, 0), 0.0);
  app.published(0.0);
  int due = 0;
  for (double t = 0.0; t < 10.0; t += 0.02) {
    if (static_cast<int>(t * 50) % 20 == 0) feed(app, game(18, 0), t);  // 2.5 Hz, all the same
    if (app.tick(t)) {
      ++due;
      app.published(t);
    }
  }
  EXPECT_GE(due, 9);
  EXPECT_LE(due, 10);
}

TEST(GameControllerApp, MalformedDatagramsAndOtherTeamsAreCountedApart) {
  GameControllerApp app(config_team(7, 3));
  std::vector<std::uint8_t> good = gc::encode(game(19, 0));
  std::vector<std::uint8_t> header = good, version = good, shorter = good, range = good;
  header[0] = 'X';
  version[4] = 20;
  shorter.pop_back();
  range[10] = 9;  // state
  for (const auto* bytes : {&header, &version, &shorter, &range}) {
    const DatagramResult r = app.on_datagram(bytes->data(), bytes->size(), kController, 1.0);
    EXPECT_EQ(r.outcome, DatagramOutcome::kDropped);
    EXPECT_FALSE(r.changed);
  }
  GameControllerApp other(config_team(5, 3));  // neither team of the packet
  EXPECT_EQ(other.on_datagram(good.data(), good.size(), kController, 1.0).outcome,
            DatagramOutcome::kOtherTeam);
  EXPECT_FALSE(other.view().heard) << "another game's packet is no sign of our controller";
  EXPECT_FALSE(other.return_address()) << "nor the address to answer to";
  EXPECT_EQ(other.counters().other_team, 1u);
  EXPECT_EQ(other.counters().dropped_total(), 0u) << "not ours is not an error";

  const GameControllerCounters& c = app.counters();
  EXPECT_EQ(c.datagrams, 4u);
  EXPECT_EQ(c.taken, 0u);
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_EQ(c.dropped[i], 1u) << health_key(static_cast<gc::DropReason>(i));
  EXPECT_FALSE(app.view().heard);
  EXPECT_EQ(app.health_detail(2.0),
            "taken=0 other_team=0 wrong_header=1 unknown_version=1 wrong_length=1 field_out_of_range=1 "
            "returns=0 returns_failed=0 fused=0 bad_fused=0 since_last=never");
}

TEST(GameControllerApp, ReturnPacketCarriesTheFusedPoseOnceTheControllerIsHeard) {
  GameControllerApp app(config_team(7, 3));
  ASSERT_TRUE(app.on_fused_pose(1.25, -0.5, 0.75));
  EXPECT_FALSE(app.return_due(0.0)) << "no address yet: nothing is sent";
  feed(app, game(18, 1), 1.0);
  ASSERT_EQ(app.return_address(), kController);
  const auto r = app.return_due(1.0);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->player_num, 3);
  EXPECT_EQ(r->team_num, 7);
  EXPECT_EQ(r->fallen, 0);
  EXPECT_FLOAT_EQ(r->pose[0], 1250.0f);
  EXPECT_FLOAT_EQ(r->pose[1], -500.0f);
  EXPECT_FLOAT_EQ(r->pose[2], 0.75f);
  EXPECT_FLOAT_EQ(r->ball_age, -1.0f);
  // Its bytes are the 32-byte RGrt 4 packet.
  const auto bytes = gc::encode_return(*r);
  const auto back = gc::decode_return(bytes.data(), bytes.size());
  ASSERT_TRUE(back);
  EXPECT_FLOAT_EQ(back->pose[0], 1250.0f);
  // About once a second.
  EXPECT_FALSE(app.return_due(1.5));
  EXPECT_TRUE(app.return_due(2.0));
  // A bad fused pose is counted and the last good one kept; the heading is wrapped to (-pi, pi].
  EXPECT_FALSE(app.on_fused_pose(std::nan(""), 0.0, 0.0));
  EXPECT_FALSE(app.on_fused_pose(1e9, 0.0, 0.0));
  EXPECT_EQ(app.counters().fused_dropped, 2u);
  EXPECT_FLOAT_EQ(app.return_data().pose[0], 1250.0f);
  ASSERT_TRUE(app.on_fused_pose(-2.0, 3.0, 2.0 * M_PI + 0.5));
  EXPECT_NEAR(app.return_data().pose[2], 0.5f, 1e-5);
  EXPECT_FLOAT_EQ(app.return_data().pose[0], -2000.0f);
}

TEST(GameControllerApp, AConfiguredReturnAddressIsUsedFromTheStart) {
  GameControllerAppConfig c = config_team(7, 3);
  c.return_address = 0x7F000001;
  GameControllerApp app(c);
  ASSERT_TRUE(app.return_due(0.0)) << "sent before any packet: the address is known";
  feed(app, game(18, 0), 1.0);
  EXPECT_EQ(app.return_address(), 0x7F000001u) << "the configured address wins over the sender's";
}

TEST(GameControllerApp, BadSettingsAreRefusedWithTheirName) {
  EXPECT_NE(config_team(0, 3).validate().find("team_number"), std::string::npos);
  EXPECT_NE(config_team(255, 3).validate().find("team_number"), std::string::npos);
  EXPECT_NE(config_team(7, 21).validate().find("player_number"), std::string::npos);
  GameControllerAppConfig c = config_team(7, 3);
  c.silence_timeout = 0.0;
  EXPECT_NE(c.validate().find("silence_timeout"), std::string::npos);
  EXPECT_THROW(GameControllerApp{c}, std::invalid_argument);
  EXPECT_EQ(config_team(7, 20).validate(), "");
}

}  // namespace
}  // namespace ilm
