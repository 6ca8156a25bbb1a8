#pragma once
// ilm-gamecontroller's logic, without DDS or sockets (unit-tested on its own): GameController
// datagrams in, this robot's view of the game out (what `game_state` publishes), silence noticed,
// and the return packet built from the fused pose. The service (gamecontroller_service.hpp) owns
// the UDP socket and the DDS endpoints and calls it with the time of a steady clock.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "ilm/gamecontroller/packets.hpp"

namespace ilm {

struct GameControllerAppConfig {
  int team_number = 0;           ///< 1..255: the team whose entry is this robot's
  int player_number = 0;         ///< 1..20: index + 1 into the team's players[]
  double silence_timeout = 2.0;  ///< [s] without a packet for our team: the GameController is silent
  double publish_period = 1.0;   ///< [s] game_state is published again at least this often
  double return_period = 1.0;    ///< [s] between two return packets
  /// IPv4 address (host order) to send return packets to from the start; unset: the address of
  /// the GameController, once one of its packets for our team has been taken.
  std::optional<std::uint32_t> return_address;
  /// "" when the values are usable, else which one is wrong and why.
  std::string validate() const;
};

/// What `game_state` says: the last packet taken for this robot's team and its entry in it.
struct GameControllerView {
  bool heard = false;        ///< a packet for our team has been taken
  bool alive = false;        ///< the last one within the silence timeout
  double received_at = 0.0;  ///< [s] steady clock, of the last packet taken
  std::uint8_t version = 0;
  std::uint8_t packet_number = 0;
  gamecontroller::GameState state = gamecontroller::GameState::kInitial;
  gamecontroller::GamePhase phase = gamecontroller::GamePhase::kNormal;
  gamecontroller::SetPlay set_play = gamecontroller::SetPlay::kNone;
  bool stopped = false;
  bool first_half = true;
  std::uint8_t kicking_team = gamecontroller::kKickingTeamNone;
  bool our_kick_off = false;
  std::int16_t secs_remaining = 0;
  std::int16_t secondary_time = 0;
  int team_index = 0;  ///< our team's place in teams[] (swaps with the sides)
  std::uint8_t opponent_team_number = 0;
  std::uint8_t own_score = 0, opponent_score = 0;
  gamecontroller::RobotInfo robot;  ///< this robot's penalty, seconds till unpenalised, warnings, cautions

  bool penalized() const { return robot.penalty != gamecontroller::Penalty::kNone; }
  /// [s] since the last packet taken at `now`; -1 before the first.
  double packet_age(double now) const { return heard ? now - received_at : -1.0; }
};

/// True when the two views differ in what a reader acts on: the state, phase, set play, the clock
/// stopped, the half, the kicking team, the score, the team's side, this robot's penalty, warnings
/// and cautions, whether the GameController is heard and alive. Counters that run down with the
/// clock (secs_remaining, secondary_time, secs_till_unpenalised) and the packet number are not
/// changes: the periodic sample carries them.
bool game_changed(const GameControllerView& before, const GameControllerView& after);

/// Datagrams by what became of them, and the return packets (ilm-gamecontroller's health).
struct GameControllerCounters {
  unsigned long long datagrams = 0;             ///< every datagram read from the socket
  unsigned long long taken = 0;                 ///< whole, valid and for our team
  unsigned long long other_team = 0;            ///< valid but for two other teams: counted, not an error
  std::array<unsigned long long, 4> dropped{};  ///< refused, by gamecontroller::DropReason
  unsigned long long fused_taken = 0, fused_dropped = 0;  ///< fused poses (non-finite, off any field)
  unsigned long long returns_sent = 0, returns_failed = 0;
  unsigned long long dropped_total() const;
};

enum class DatagramOutcome { kTaken, kOtherTeam, kDropped };

struct DatagramResult {
  DatagramOutcome outcome = DatagramOutcome::kDropped;
  gamecontroller::DropReason reason = gamecontroller::DropReason::kWrongHeader;  ///< when dropped
  std::string detail;    ///< when dropped: which field, which length
  bool changed = false;  ///< the game changed: publish game_state now
};

class GameControllerApp {
 public:
  /// Throws std::invalid_argument when `config` does not validate.
  explicit GameControllerApp(const GameControllerAppConfig& config);

  /// One datagram from `sender_ipv4` (host order) read at `now` [s, steady clock].
  DatagramResult on_datagram(const std::uint8_t* bytes, std::size_t size, std::uint32_t sender_ipv4,
                             double now);
  /// Notices silence at `now`; true when game_state is due: the GameController just went silent,
  /// or `publish_period` has passed since the last publication (published()).
  bool tick(double now);
  /// game_state was published at `now`.
  void published(double now) { last_published_ = now; }

  /// The newest fused pose (world frame: m, m, rad; +x toward the goal the team attacks). False,
  /// and counted, when it is not finite or is farther than 100 m from the centre spot: the last
  /// good pose is kept.
  bool on_fused_pose(double x, double y, double theta);

  /// Where return packets go: the configured address, else the GameController's once heard.
  std::optional<std::uint32_t> return_address() const { return return_address_; }
  /// The return packet due at `now` (nullopt: none due, or no address to send it to yet); the
  /// caller sends it and reports with return_sent().
  std::optional<gamecontroller::ReturnData> return_due(double now);
  void return_sent(bool ok) { ok ? ++counters_.returns_sent : ++counters_.returns_failed; }
  /// The return packet for the newest fused pose: mm, mm, rad, fallen 0, no ball (-1).
  gamecontroller::ReturnData return_data() const;

  const GameControllerView& view() const { return view_; }
  const GameControllerCounters& counters() const { return counters_; }
  const GameControllerAppConfig& config() const { return config_; }
  /// "taken=.. other_team=.. wrong_header=.. .. since_last=1.2" (since_last=never before any).
  std::string health_detail(double now) const;
  /// One line for the health note and the log: alive, silent for how long, or never heard.
  std::string liveness(double now) const;

 private:
  GameControllerAppConfig config_;
  GameControllerView view_;
  GameControllerCounters counters_;
  double last_published_ = -1e300;
  double last_return_ = -1e300;
  std::optional<std::uint32_t> return_address_;
  std::array<double, 3> pose_{0.0, 0.0, 0.0};  ///< [m, m, rad]
};

/// The health key of a drop reason: "wrong_header", "unknown_version", "wrong_length",
/// "field_out_of_range".
const char* health_key(gamecontroller::DropReason reason);

}  // namespace ilm
