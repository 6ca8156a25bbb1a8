// The GameController's datagrams, built here byte by byte from the layout of its public header
// (RoboCupGameControlData.h of the Humanoid League's GameController; packets.hpp repeats it), and
// decoded; both versions, both team orders; malformed ones refused with their reason.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "ilm/gamecontroller/packets.hpp"

namespace ilm::gamecontroller {
namespace {

/// Appends little-endian fields, as the GameController writes them.
struct Bytes {
  std::vector<std::uint8_t> b;
  Bytes& u8(int v) {
    b.push_back(static_cast<std::uint8_t>(v));
    return *this;
  }
  Bytes& u16(int v) { return u8(v & 0xff).u8((v >> 8) & 0xff); }
  Bytes& text(const char* s) {
    for (int i = 0; i < 4; ++i) u8(s[i]);
    return *this;
  }
};

/// A packet of `version` (18 or 19): state PLAYING in the second half, team 7 on side `own_side`
/// against team 12; team 7's player 3 penalized (pushing, 25 s left, v19: 1 warning, 2 cautions).
std::vector<std::uint8_t> game_packet(int version, int own_side, int state = 3, int penalty = 9) {
  Bytes p;
  p.text("RGme").u8(version).u8(42).u8(4).u8(1).u8(0).u8(0).u8(state).u8(0).u8(0).u8(12);
  p.u16(300).u16(static_cast<std::uint16_t>(-5));  // secsRemaining 300, secondaryTime -5
  for (int side = 0; side < 2; ++side) {
    const bool own = side == own_side;
    p.u8(own ? 7 : 12).u8(own ? 0 : 1).u8(own ? 2 : 3).u8(1).u8(own ? 2 : 1).u8(0).u16(0x0102).u16(1200);
    for (int player = 1; player <= kMaxPlayers; ++player) {
      const bool penalized = own && player == 3;
      p.u8(penalized ? penalty : 0).u8(penalized ? 25 : 0);
      if (version == 19) p.u8(penalized ? 1 : 0).u8(penalized ? 2 : 0);
    }
  }
  return p.b;
}

TEST(GameControllerPackets, Version18Is118BytesAndDecodesEveryField) {
  const std::vector<std::uint8_t> bytes = game_packet(18, 0);
  ASSERT_EQ(bytes.size(), 118u);
  EXPECT_EQ(packet_size(18), 118u);
  const Decoded d = decode(bytes);
  ASSERT_TRUE(d.data) << to_string(d.reason) << ": " << d.detail;
  const GameControlData& g = *d.data;
  EXPECT_EQ(g.version, 18);
  EXPECT_EQ(g.packet_number, 42);
  EXPECT_EQ(g.players_per_team, 4);
  EXPECT_EQ(g.competition_type, 1);
  EXPECT_FALSE(g.stopped);
  EXPECT_EQ(g.phase, GamePhase::kNormal);
  EXPECT_EQ(g.state, GameState::kPlaying);
  EXPECT_EQ(g.set_play, SetPlay::kNone);
  EXPECT_FALSE(g.first_half);
  EXPECT_EQ(g.kicking_team, 12);
  EXPECT_EQ(g.secs_remaining, 300);
  EXPECT_EQ(g.secondary_time, -5);
  EXPECT_EQ(g.teams[0].team_number, 7);
  EXPECT_EQ(g.teams[0].goalkeeper_colour, 2);
  EXPECT_EQ(g.teams[0].score, 2);
  EXPECT_EQ(g.teams[0].single_shots, 0x0102);
  EXPECT_EQ(g.teams[0].message_budget, 1200);
  EXPECT_EQ(g.teams[1].team_number, 12);
  EXPECT_EQ(g.teams[0].players[2].penalty, Penalty::kPushing);
  EXPECT_EQ(g.teams[0].players[2].secs_till_unpenalised, 25);
  EXPECT_EQ(g.teams[0].players[2].warnings, 0);  // not in version 18
  EXPECT_EQ(g.teams[0].players[1].penalty, Penalty::kNone);
}

TEST(GameControllerPackets, Version19Is198BytesWithWarningsAndCautions) {
  const std::vector<std::uint8_t> bytes = game_packet(19, 0);
  ASSERT_EQ(bytes.size(), 198u);
  const Decoded d = decode(bytes);
  ASSERT_TRUE(d.data) << to_string(d.reason) << ": " << d.detail;
  const RobotInfo& robot = d.data->teams[0].players[2];
  EXPECT_EQ(robot.penalty, Penalty::kPushing);
  EXPECT_EQ(robot.secs_till_unpenalised, 25);
  EXPECT_EQ(robot.warnings, 1);
  EXPECT_EQ(robot.cautions, 2);
  EXPECT_EQ(d.data->teams[1].team_number, 12);
  EXPECT_EQ(d.data->teams[1].message_budget, 1200);
}

TEST(GameControllerPackets, TheOwnRobotIsFoundByTeamNumberOnEitherSide) {
  for (const int version : {18, 19})
    for (const int own_side : {0, 1}) {
      const Decoded d = decode(game_packet(version, own_side));
      ASSERT_TRUE(d.data);
      const auto own = find_own(*d.data, 7, 3);
      ASSERT_TRUE(own) << "version " << version << ", side " << own_side;
      EXPECT_EQ(own->team_index, own_side);
      EXPECT_EQ(own->team->team_number, 7);
      EXPECT_EQ(own->robot->penalty, Penalty::kPushing);
      EXPECT_EQ(find_own(*d.data, 7, 2)->robot->penalty, Penalty::kNone);
      EXPECT_EQ(find_own(*d.data, 12, 3)->robot->penalty, Penalty::kNone);  // the other team's 3
      EXPECT_FALSE(find_own(*d.data, 8, 3)) << "no team 8 in this game";
      EXPECT_FALSE(find_own(*d.data, 7, 0)) << "player numbers start at 1";
      EXPECT_FALSE(find_own(*d.data, 7, 21));
    }
}

/// The reason `bytes` is refused (a failure when it is taken).
DropReason reason_of(const std::vector<std::uint8_t>& bytes) {
  const Decoded d = decode(bytes);
  EXPECT_FALSE(d.data) << "a malformed packet was taken";
  EXPECT_FALSE(d.detail.empty());
  return d.reason;
}

TEST(GameControllerPackets, AShortALongAndAnEmptyPacketAreWrongLength) {
  std::vector<std::uint8_t> shorter = game_packet(18, 0);
  shorter.pop_back();
  EXPECT_EQ(reason_of(shorter), DropReason::kWrongLength);
  std::vector<std::uint8_t> longer = game_packet(19, 0);
  longer.push_back(0);
  EXPECT_EQ(reason_of(longer), DropReason::kWrongLength);
  EXPECT_EQ(reason_of({}), DropReason::kWrongLength);
  EXPECT_EQ(reason_of({'R', 'G', 'm'}), DropReason::kWrongLength);
  // A version 18 layout that says 19 (and the reverse) is refused, not misread.
  std::vector<std::uint8_t> relabelled = game_packet(18, 0);
  relabelled[4] = 19;
  EXPECT_EQ(reason_of(relabelled), DropReason::kWrongLength);
  relabelled = game_packet(19, 0);
  relabelled[4] = 18;
  EXPECT_EQ(reason_of(relabelled), DropReason::kWrongLength);
}

TEST(GameControllerPackets, AWrongHeaderOrAnUnknownVersionIsRefused) {
  std::vector<std::uint8_t> bytes = game_packet(18, 0);
  bytes[3] = 'x';
  EXPECT_EQ(reason_of(bytes), DropReason::kWrongHeader);
  std::vector<std::uint8_t> spl = game_packet(18, 0);  // the SPL's and the return packet's headers
  std::memcpy(spl.data(), "RGrt", 4);
  EXPECT_EQ(reason_of(spl), DropReason::kWrongHeader);
  for (const int version : {0, 14, 17, 20, 255}) {
    bytes = game_packet(18, 0);
    bytes[4] = static_cast<std::uint8_t>(version);
    EXPECT_EQ(reason_of(bytes), DropReason::kUnknownVersion) << version;
  }
}

TEST(GameControllerPackets, AFieldOutOfItsRangeIsRefusedNamingTheField) {
  const auto detail_of = [](std::vector<std::uint8_t> bytes, std::size_t at, int value) {
    bytes[at] = static_cast<std::uint8_t>(value);
    const Decoded d = decode(bytes);
    EXPECT_FALSE(d.data);
    EXPECT_EQ(d.reason, DropReason::kFieldOutOfRange);
    return d.detail;
  };
  const std::vector<std::uint8_t> v18 = game_packet(18, 0);
  EXPECT_EQ(detail_of(v18, 6, 21), "playersPerTeam 21");
  EXPECT_EQ(detail_of(v18, 8, 2), "stopped 2");
  EXPECT_EQ(detail_of(v18, 9, 4), "gamePhase 4");
  EXPECT_EQ(detail_of(v18, 10, 5), "state 5");
  EXPECT_EQ(detail_of(v18, 11, 7), "setPlay 7");
  EXPECT_EQ(detail_of(v18, 12, 2), "firstHalf 2");
  EXPECT_EQ(detail_of(v18, 18 + 3, 21), "teams[0].goalkeeper 21");
  // teams[1].players[19].penalty: the last RobotInfo of the packet.
  EXPECT_EQ(detail_of(v18, 118 - 2, 12), "teams[1].players[19].penalty 12");
  EXPECT_EQ(detail_of(game_packet(19, 0), 198 - 4, 12), "teams[1].players[19].penalty 12");
}

TEST(GameControllerPackets, EncodeWritesTheSameBytesTheLayoutGives) {
  for (const int version : {18, 19}) {
    const std::vector<std::uint8_t> bytes = game_packet(version, 1);
    const Decoded d = decode(bytes);
    ASSERT_TRUE(d.data);
    EXPECT_EQ(encode(*d.data), bytes) << "version " << version;
  }
  GameControlData other;
  other.version = 17;
  EXPECT_THROW(encode(other), std::invalid_argument);
}

TEST(GameControllerPackets, TheReturnPacketIs32LittleEndianBytes) {
  ReturnData r;
  r.player_num = 3;
  r.team_num = 7;
  r.fallen = 0;
  r.pose = {1500.0f, -250.5f, 1.25f};
  r.ball_age = -1.0f;
  const auto bytes = encode_return(r);
  ASSERT_EQ(bytes.size(), 32u);
  EXPECT_EQ(std::memcmp(bytes.data(), "RGrt", 4), 0);
  EXPECT_EQ(bytes[4], 4);  // version
  EXPECT_EQ(bytes[5], 3);  // playerNum
  EXPECT_EQ(bytes[6], 7);  // teamNum
  EXPECT_EQ(bytes[7], 0);  // fallen
  // pose[0] = 1500.0f = 0x44BB8000, little-endian
  EXPECT_EQ(bytes[8], 0x00);
  EXPECT_EQ(bytes[9], 0x80);
  EXPECT_EQ(bytes[10], 0xBB);
  EXPECT_EQ(bytes[11], 0x44);
  // ballAge = -1.0f = 0xBF800000
  EXPECT_EQ(bytes[20], 0x00);
  EXPECT_EQ(bytes[23], 0xBF);
  const auto back = decode_return(bytes.data(), bytes.size());
  ASSERT_TRUE(back);
  EXPECT_EQ(back->player_num, 3);
  EXPECT_EQ(back->team_num, 7);
  EXPECT_FLOAT_EQ(back->pose[1], -250.5f);
  EXPECT_FLOAT_EQ(back->pose[2], 1.25f);
  EXPECT_FLOAT_EQ(back->ball_age, -1.0f);
  EXPECT_FALSE(decode_return(bytes.data(), 31));
  std::array<std::uint8_t, 32> wrong = bytes;
  wrong[4] = 3;
  EXPECT_FALSE(decode_return(wrong.data(), wrong.size()));
}

// Seeded random datagrams, half of them with a right header, version and length: whatever is taken
// is exactly what the bytes say (encoding it again gives the same bytes), whatever is not has a reason.
TEST(GameControllerPackets, RandomDatagramsAreTakenWholeOrRefused) {
  std::mt19937 rng(20261222u);
  int taken = 0;
  for (int i = 0; i < 20000; ++i) {
    const int version = (i % 4 == 0) ? 18 : (i % 4 == 1) ? 19 : static_cast<int>(rng() % 256);
    const std::size_t size = (i % 2 == 0) ? packet_size(static_cast<std::uint8_t>(version)) : rng() % 300;
    std::vector<std::uint8_t> bytes(size);
    for (auto& b : bytes) b = static_cast<std::uint8_t>(rng() % 50 == 0 ? rng() % 256 : rng() % 2);
    if (i % 2 == 0 && size >= 5) {
      std::memcpy(bytes.data(), "RGme", 4);
      bytes[4] = static_cast<std::uint8_t>(version);
    }
    const Decoded d = decode(bytes);
    if (!d.data) {
      EXPECT_FALSE(d.detail.empty());
      continue;
    }
    ++taken;
    EXPECT_EQ(encode(*d.data), bytes);
  }
  EXPECT_GT(taken, 100) << "the generator should make some valid packets";
}

}  // namespace
}  // namespace ilm::gamecontroller
