#include "ilm/gamecontroller/packets.hpp"

#include <cstring>
#include <stdexcept>

namespace ilm::gamecontroller {
namespace {

constexpr char kDataHeader[4] = {'R', 'G', 'm', 'e'};
constexpr char kReturnHeader[4] = {'R', 'G', 'r', 't'};
constexpr std::uint8_t kReturnVersion = 4;
constexpr std::size_t kFixedPart = 18;  ///< header to secondaryTime

std::size_t robot_info_size(std::uint8_t version) {
  return version == 19 ? 4 : 2;
}
std::size_t team_info_size(std::uint8_t version) {
  return 10 + kMaxPlayers * robot_info_size(version);
}

/// Reads the packet in order; the size is checked before any read.
class Reader {
 public:
  explicit Reader(const std::uint8_t* bytes) : p_(bytes) {}
  std::uint8_t u8() { return *p_++; }
  std::uint16_t u16() {
    const auto v = static_cast<std::uint16_t>(p_[0] | (p_[1] << 8));
    p_ += 2;
    return v;
  }
  std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
  float f32() {
    const std::uint32_t bits = static_cast<std::uint32_t>(p_[0]) | (static_cast<std::uint32_t>(p_[1]) << 8) |
                               (static_cast<std::uint32_t>(p_[2]) << 16) |
                               (static_cast<std::uint32_t>(p_[3]) << 24);
    p_ += 4;
    float v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }

 private:
  const std::uint8_t* p_;
};

class Writer {
 public:
  explicit Writer(std::uint8_t* bytes) : p_(bytes) {}
  void u8(std::uint8_t v) { *p_++ = v; }
  void u16(std::uint16_t v) {
    u8(static_cast<std::uint8_t>(v & 0xff));
    u8(static_cast<std::uint8_t>(v >> 8));
  }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void f32(float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    for (int shift = 0; shift < 32; shift += 8) u8(static_cast<std::uint8_t>((bits >> shift) & 0xff));
  }

 private:
  std::uint8_t* p_;
};

Decoded refused(DropReason reason, std::string detail) {
  Decoded d;
  d.reason = reason;
  d.detail = std::move(detail);
  return d;
}

/// `value` as an enumerator of E when it is at most `last`.
template <class E>
bool in_range(std::uint8_t value, E last, E& out) {
  if (value > static_cast<std::uint8_t>(last)) return false;
  out = static_cast<E>(value);
  return true;
}

}  // namespace

const char* to_string(GameState state) {
  switch (state) {
    case GameState::kInitial:
      return "initial";
    case GameState::kReady:
      return "ready";
    case GameState::kSet:
      return "set";
    case GameState::kPlaying:
      return "playing";
    case GameState::kFinished:
      return "finished";
  }
  return "?";
}

const char* to_string(GamePhase phase) {
  switch (phase) {
    case GamePhase::kNormal:
      return "normal";
    case GamePhase::kPenaltyShoot:
      return "penalty shoot-out";
    case GamePhase::kExtraTime:
      return "extra time";
    case GamePhase::kTimeout:
      return "timeout";
  }
  return "?";
}

const char* to_string(Penalty penalty) {
  switch (penalty) {
    case Penalty::kNone:
      return "none";
    case Penalty::kIllegalPositioning:
      return "illegal positioning";
    case Penalty::kMotionInSet:
      return "motion in set";
    case Penalty::kLocalGameStuck:
      return "local game stuck";
    case Penalty::kIncapableRobot:
      return "incapable robot";
    case Penalty::kPickUp:
      return "pick-up";
    case Penalty::kBallHolding:
      return "ball holding";
    case Penalty::kLeavingTheField:
      return "leaving the field";
    case Penalty::kPlayingWithArmsHands:
      return "playing with arms or hands";
    case Penalty::kPushing:
      return "pushing";
    case Penalty::kSentOff:
      return "sent off";
    case Penalty::kSubstitute:
      return "substitute";
  }
  return "?";
}

const char* to_string(DropReason reason) {
  switch (reason) {
    case DropReason::kWrongHeader:
      return "wrong header";
    case DropReason::kUnknownVersion:
      return "unknown version";
    case DropReason::kWrongLength:
      return "wrong length";
    case DropReason::kFieldOutOfRange:
      return "field out of range";
  }
  return "?";
}

std::size_t packet_size(std::uint8_t version) {
  if (version != 18 && version != 19) return 0;
  return kFixedPart + 2 * team_info_size(version);
}

Decoded decode(const std::uint8_t* bytes, std::size_t size) {
  if (size < 5) return refused(DropReason::kWrongLength, std::to_string(size) + " bytes");
  if (std::memcmp(bytes, kDataHeader, 4) != 0) return refused(DropReason::kWrongHeader, "not \"RGme\"");
  const std::uint8_t version = bytes[4];
  const std::size_t expected = packet_size(version);
  if (expected == 0) return refused(DropReason::kUnknownVersion, "version " + std::to_string(version));
  if (size != expected)
    return refused(DropReason::kWrongLength, std::to_string(size) + " bytes, version " +
                                                 std::to_string(version) + " has " +
                                                 std::to_string(expected));
  Reader in(bytes + 5);
  GameControlData d;
  d.version = version;
  d.packet_number = in.u8();
  d.players_per_team = in.u8();
  d.competition_type = in.u8();
  const std::uint8_t stopped = in.u8();
  const std::uint8_t phase = in.u8();
  const std::uint8_t state = in.u8();
  const std::uint8_t set_play = in.u8();
  const std::uint8_t first_half = in.u8();
  d.kicking_team = in.u8();
  d.secs_remaining = in.i16();
  d.secondary_time = in.i16();
  const auto out_of_range = [](const std::string& field, int value) {
    return refused(DropReason::kFieldOutOfRange, field + " " + std::to_string(value));
  };
  if (d.players_per_team > kMaxPlayers) return out_of_range("playersPerTeam", d.players_per_team);
  if (stopped > 1) return out_of_range("stopped", stopped);
  if (!in_range(phase, GamePhase::kTimeout, d.phase)) return out_of_range("gamePhase", phase);
  if (!in_range(state, GameState::kFinished, d.state)) return out_of_range("state", state);
  if (!in_range(set_play, SetPlay::kCornerKick, d.set_play)) return out_of_range("setPlay", set_play);
  if (first_half > 1) return out_of_range("firstHalf", first_half);
  d.stopped = stopped == 1;
  d.first_half = first_half == 1;
  for (int t = 0; t < 2; ++t) {
    TeamInfo& team = d.teams[static_cast<std::size_t>(t)];
    const std::string where = "teams[" + std::to_string(t) + "].";
    team.team_number = in.u8();
    team.field_player_colour = in.u8();
    team.goalkeeper_colour = in.u8();
    team.goalkeeper = in.u8();
    team.score = in.u8();
    team.penalty_shot = in.u8();
    team.single_shots = in.u16();
    team.message_budget = in.u16();
    if (team.goalkeeper > kMaxPlayers) return out_of_range(where + "goalkeeper", team.goalkeeper);
    for (int p = 0; p < kMaxPlayers; ++p) {
      RobotInfo& robot = team.players[static_cast<std::size_t>(p)];
      const std::uint8_t penalty = in.u8();
      robot.secs_till_unpenalised = in.u8();
      if (version == 19) {
        robot.warnings = in.u8();
        robot.cautions = in.u8();
      }
      if (!in_range(penalty, Penalty::kSubstitute, robot.penalty))
        return out_of_range(where + "players[" + std::to_string(p) + "].penalty", penalty);
    }
  }
  Decoded ok;
  ok.data = d;
  return ok;
}

std::vector<std::uint8_t> encode(const GameControlData& d) {
  const std::size_t size = packet_size(d.version);
  if (size == 0)
    throw std::invalid_argument("GameController packet version " + std::to_string(d.version) +
                                ": expected 18 or 19");
  std::vector<std::uint8_t> bytes(size);
  std::memcpy(bytes.data(), kDataHeader, 4);
  Writer out(bytes.data() + 4);
  out.u8(d.version);
  out.u8(d.packet_number);
  out.u8(d.players_per_team);
  out.u8(d.competition_type);
  out.u8(d.stopped ? 1 : 0);
  out.u8(static_cast<std::uint8_t>(d.phase));
  out.u8(static_cast<std::uint8_t>(d.state));
  out.u8(static_cast<std::uint8_t>(d.set_play));
  out.u8(d.first_half ? 1 : 0);
  out.u8(d.kicking_team);
  out.i16(d.secs_remaining);
  out.i16(d.secondary_time);
  for (const TeamInfo& team : d.teams) {
    out.u8(team.team_number);
    out.u8(team.field_player_colour);
    out.u8(team.goalkeeper_colour);
    out.u8(team.goalkeeper);
    out.u8(team.score);
    out.u8(team.penalty_shot);
    out.u16(team.single_shots);
    out.u16(team.message_budget);
    for (const RobotInfo& robot : team.players) {
      out.u8(static_cast<std::uint8_t>(robot.penalty));
      out.u8(robot.secs_till_unpenalised);
      if (d.version == 19) {
        out.u8(robot.warnings);
        out.u8(robot.cautions);
      }
    }
  }
  return bytes;
}

std::optional<OwnRobot> find_own(const GameControlData& data, std::uint8_t team_number, int player_number) {
  if (player_number < 1 || player_number > kMaxPlayers) return std::nullopt;
  for (int t = 0; t < 2; ++t) {
    const TeamInfo& team = data.teams[static_cast<std::size_t>(t)];
    if (team.team_number != team_number) continue;
    return OwnRobot{t, &team, &team.players[static_cast<std::size_t>(player_number - 1)]};
  }
  return std::nullopt;
}

std::array<std::uint8_t, kReturnPacketSize> encode_return(const ReturnData& d) {
  std::array<std::uint8_t, kReturnPacketSize> bytes{};
  std::memcpy(bytes.data(), kReturnHeader, 4);
  Writer out(bytes.data() + 4);
  out.u8(kReturnVersion);
  out.u8(d.player_num);
  out.u8(d.team_num);
  out.u8(d.fallen);
  for (const float v : d.pose) out.f32(v);
  out.f32(d.ball_age);
  for (const float v : d.ball) out.f32(v);
  return bytes;
}

std::optional<ReturnData> decode_return(const std::uint8_t* bytes, std::size_t size) {
  if (size != kReturnPacketSize || std::memcmp(bytes, kReturnHeader, 4) != 0 || bytes[4] != kReturnVersion)
    return std::nullopt;
  Reader in(bytes + 5);
  ReturnData d;
  d.player_num = in.u8();
  d.team_num = in.u8();
  d.fallen = in.u8();
  for (float& v : d.pose) v = in.f32();
  d.ball_age = in.f32();
  for (float& v : d.ball) v = in.f32();
  return d;
}

}  // namespace ilm::gamecontroller
