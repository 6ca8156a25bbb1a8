#pragma once
// The RoboCup Humanoid League GameController's packets, as its public C header
// game_controller_msgs/headers/RoboCupGameControlData.h lays them out (packed, little-endian):
//
//   RoboCupGameControlData "RGme", to port 3838, 2 to 5 times a second:
//     header[4], uint8 version, packetNumber, playersPerTeam, competitionType, stopped, gamePhase,
//     state, setPlay, firstHalf, kickingTeam, int16 secsRemaining, int16 secondaryTime,
//     TeamInfo teams[2] = {uint8 teamNumber, fieldPlayerColour, goalkeeperColour, goalkeeper,
//     score, penaltyShot, uint16 singleShots, uint16 messageBudget, RobotInfo players[20]}
//     version 18: RobotInfo = {uint8 penalty, secsTillUnpenalised}                    118 bytes
//     version 19: RobotInfo = {uint8 penalty, secsTillUnpenalised, warnings, cautions} 198 bytes
//
//   RoboCupGameControlReturnData "RGrt" version 4, to the GameController's port 3939, 32 bytes:
//     header[4], uint8 version, playerNum, teamNum, fallen, float pose[3] (mm, mm, rad; +x toward
//     the goal the team attacks), float ballAge (-1: no ball), float ball[2] (mm, robot frame).
//
// teams[0] and teams[1] swap with the sides: a robot finds its own team by its team number
// (find_own). A packet of another version, with a wrong header or length, or with a field out of
// its range is refused with the reason, never read in part.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ilm::gamecontroller {

inline constexpr int kDataPort = 3838;    ///< the GameController sends to it
inline constexpr int kReturnPort = 3939;  ///< robots answer to it
inline constexpr int kMaxPlayers = 20;    ///< players[] of each team, whatever playersPerTeam says
inline constexpr std::uint8_t kKickingTeamNone = 255;

enum class GameState : std::uint8_t { kInitial = 0, kReady = 1, kSet = 2, kPlaying = 3, kFinished = 4 };
enum class GamePhase : std::uint8_t { kNormal = 0, kPenaltyShoot = 1, kExtraTime = 2, kTimeout = 3 };
enum class SetPlay : std::uint8_t {
  kNone = 0,
  kDirectFreeKick = 1,
  kIndirectFreeKick = 2,
  kPenaltyKick = 3,
  kThrowIn = 4,
  kGoalKick = 5,
  kCornerKick = 6,
};
enum class Penalty : std::uint8_t {
  kNone = 0,
  kIllegalPositioning = 1,
  kMotionInSet = 2,  ///< served in place: the robot is not carried off
  kLocalGameStuck = 3,
  kIncapableRobot = 4,
  kPickUp = 5,
  kBallHolding = 6,
  kLeavingTheField = 7,
  kPlayingWithArmsHands = 8,
  kPushing = 9,
  kSentOff = 10,
  kSubstitute = 11,
};

const char* to_string(GameState state);
const char* to_string(GamePhase phase);
const char* to_string(Penalty penalty);

struct RobotInfo {
  Penalty penalty = Penalty::kNone;
  std::uint8_t secs_till_unpenalised = 0;
  std::uint8_t warnings = 0;  ///< version 19 only (0 in 18)
  std::uint8_t cautions = 0;  ///< version 19 only (0 in 18)
};

struct TeamInfo {
  std::uint8_t team_number = 0;
  std::uint8_t field_player_colour = 0;
  std::uint8_t goalkeeper_colour = 0;
  std::uint8_t goalkeeper = 0;  ///< player number of the goalkeeper, 0..20
  std::uint8_t score = 0;
  std::uint8_t penalty_shot = 0;
  std::uint16_t single_shots = 0;
  std::uint16_t message_budget = 0;
  std::array<RobotInfo, kMaxPlayers> players{};
};

struct GameControlData {
  std::uint8_t version = 18;  ///< 18 or 19: decides the layout encode() writes
  std::uint8_t packet_number = 0;
  std::uint8_t players_per_team = 0;
  std::uint8_t competition_type = 0;
  bool stopped = false;
  GamePhase phase = GamePhase::kNormal;
  GameState state = GameState::kInitial;
  SetPlay set_play = SetPlay::kNone;
  bool first_half = true;
  std::uint8_t kicking_team = kKickingTeamNone;
  std::int16_t secs_remaining = 0;
  std::int16_t secondary_time = 0;
  std::array<TeamInfo, 2> teams{};
};

/// Why a packet was refused (counted by reason in the receiving process's health).
enum class DropReason { kWrongHeader, kUnknownVersion, kWrongLength, kFieldOutOfRange };
const char* to_string(DropReason reason);

struct Decoded {
  std::optional<GameControlData> data;           ///< set when the packet is whole and valid
  DropReason reason = DropReason::kWrongHeader;  ///< when not
  std::string detail;                            ///< which field, which length
};

/// The packet's size for `version`: 118 (18), 198 (19), 0 for any other.
std::size_t packet_size(std::uint8_t version);

/// Decodes one datagram. Never reads past `size`.
Decoded decode(const std::uint8_t* bytes, std::size_t size);
inline Decoded decode(const std::vector<std::uint8_t>& bytes) {
  return decode(bytes.data(), bytes.size());
}

/// The datagram of `data` in its version's layout (what a simulated GameController sends).
/// Throws std::invalid_argument for a version other than 18 or 19.
std::vector<std::uint8_t> encode(const GameControlData& data);

/// This robot's team and entry: the team whose number is `team_number` (either side) and its
/// players[player_number - 1]; nullopt when no team has that number or the player number is not
/// 1..20.
struct OwnRobot {
  int team_index = 0;  ///< 0 or 1 in teams[]
  const TeamInfo* team = nullptr;
  const RobotInfo* robot = nullptr;
};
std::optional<OwnRobot> find_own(const GameControlData& data, std::uint8_t team_number, int player_number);

struct ReturnData {
  std::uint8_t player_num = 0;  ///< 1-based
  std::uint8_t team_num = 0;
  std::uint8_t fallen = 255;           ///< 1 fallen, 0 can play, 255 unknown
  std::array<float, 3> pose{0, 0, 0};  ///< mm, mm, rad; +x toward the goal the team attacks
  float ball_age = -1.0f;              ///< [s] -1: ball not seen
  std::array<float, 2> ball{0, 0};     ///< mm, robot frame
};
inline constexpr std::size_t kReturnPacketSize = 32;

std::array<std::uint8_t, kReturnPacketSize> encode_return(const ReturnData& data);
/// nullopt unless `size` is 32 with header "RGrt" and version 4.
std::optional<ReturnData> decode_return(const std::uint8_t* bytes, std::size_t size);

}  // namespace ilm::gamecontroller
