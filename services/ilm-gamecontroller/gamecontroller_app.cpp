#include "gamecontroller_app.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace ilm {
namespace gc = gamecontroller;

namespace {

// A fused pose farther than this from the centre spot is no pose on any field.
constexpr double kMaxFieldDistance = 100.0;  // [m]
constexpr double kPi = 3.14159265358979323846;

double wrap_angle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace

std::string GameControllerAppConfig::validate() const {
  if (team_number < 1 || team_number > 254)
    return "team_number " + std::to_string(team_number) +
           ": expected 1..254 (the GameController's team number)";
  if (player_number < 1 || player_number > gc::kMaxPlayers)
    return "player_number " + std::to_string(player_number) + ": expected 1..20";
  if (!(silence_timeout > 0.0) || !std::isfinite(silence_timeout))
    return "silence_timeout: expected a positive number of seconds";
  if (!(publish_period > 0.0) || !std::isfinite(publish_period))
    return "publish_period: expected a positive number of seconds";
  if (!(return_period > 0.0) || !std::isfinite(return_period))
    return "return_period: expected a positive number of seconds";
  return "";
}

bool game_changed(const GameControllerView& a, const GameControllerView& b) {
  return a.heard != b.heard || a.alive != b.alive || a.state != b.state || a.phase != b.phase ||
         a.set_play != b.set_play || a.stopped != b.stopped || a.first_half != b.first_half ||
         a.kicking_team != b.kicking_team || a.team_index != b.team_index ||
         a.opponent_team_number != b.opponent_team_number || a.own_score != b.own_score ||
         a.opponent_score != b.opponent_score || a.robot.penalty != b.robot.penalty ||
         a.robot.warnings != b.robot.warnings || a.robot.cautions != b.robot.cautions;
}

unsigned long long GameControllerCounters::dropped_total() const {
  unsigned long long total = fused_dropped;
  for (const unsigned long long n : dropped) total += n;
  return total;
}

const char* health_key(gc::DropReason reason) {
  switch (reason) {
    case gc::DropReason::kWrongHeader:
      return "wrong_header";
    case gc::DropReason::kUnknownVersion:
      return "unknown_version";
    case gc::DropReason::kWrongLength:
      return "wrong_length";
    case gc::DropReason::kFieldOutOfRange:
      return "field_out_of_range";
  }
  return "unknown";
}

GameControllerApp::GameControllerApp(const GameControllerAppConfig& config)
    : config_(config), return_address_(config.return_address) {
  if (const std::string error = config_.validate(); !error.empty()) throw std::invalid_argument(error);
}

DatagramResult GameControllerApp::on_datagram(const std::uint8_t* bytes, std::size_t size,
                                              std::uint32_t sender_ipv4, double now) {
  ++counters_.datagrams;
  DatagramResult result;
  const gc::Decoded decoded = gc::decode(bytes, size);
  if (!decoded.data) {
    ++counters_.dropped[static_cast<std::size_t>(decoded.reason)];
    result.reason = decoded.reason;
    result.detail = decoded.detail;
    return result;
  }
  const gc::GameControlData& d = *decoded.data;
  const auto own = gc::find_own(d, static_cast<std::uint8_t>(config_.team_number), config_.player_number);
  if (!own) {
    // Another game's controller on the same network: not ours, not an error, and not a sign of life.
    ++counters_.other_team;
    result.outcome = DatagramOutcome::kOtherTeam;
    return result;
  }
  ++counters_.taken;
  const GameControllerView before = view_;
  const gc::TeamInfo& opponent = d.teams[static_cast<std::size_t>(1 - own->team_index)];
  view_.heard = true;
  view_.alive = true;
  view_.received_at = now;
  view_.version = d.version;
  view_.packet_number = d.packet_number;
  view_.state = d.state;
  view_.phase = d.phase;
  view_.set_play = d.set_play;
  view_.stopped = d.stopped;
  view_.first_half = d.first_half;
  view_.kicking_team = d.kicking_team;
  view_.our_kick_off = d.kicking_team == own->team->team_number;
  view_.secs_remaining = d.secs_remaining;
  view_.secondary_time = d.secondary_time;
  view_.team_index = own->team_index;
  view_.opponent_team_number = opponent.team_number;
  view_.own_score = own->team->score;
  view_.opponent_score = opponent.score;
  view_.robot = *own->robot;
  if (!config_.return_address) return_address_ = sender_ipv4;  // the GameController's
  result.outcome = DatagramOutcome::kTaken;
  result.changed = game_changed(before, view_);
  return result;
}

bool GameControllerApp::tick(double now) {
  if (view_.alive && now - view_.received_at > config_.silence_timeout) {
    view_.alive = false;  // the game itself is kept as it was last heard
    return true;
  }
  return now - last_published_ >= config_.publish_period;
}

bool GameControllerApp::on_fused_pose(double x, double y, double theta) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(theta) ||
      std::hypot(x, y) > kMaxFieldDistance) {
    ++counters_.fused_dropped;
    return false;
  }
  ++counters_.fused_taken;
  pose_ = {x, y, wrap_angle(theta)};
  return true;
}

gc::ReturnData GameControllerApp::return_data() const {
  gc::ReturnData r;
  r.player_num = static_cast<std::uint8_t>(config_.player_number);
  r.team_num = static_cast<std::uint8_t>(config_.team_number);
  r.fallen = 0;  // fall detection is the motion's, not localization's: "can play"
  // The world frame is the team's (docs/algorithm.md: +x toward the goal it attacks), which is
  // the return packet's frame, so only the units change.
  r.pose = {static_cast<float>(pose_[0] * 1000.0), static_cast<float>(pose_[1] * 1000.0),
            static_cast<float>(pose_[2])};
  r.ball_age = -1.0f;  // localization sees no ball
  r.ball = {0.0f, 0.0f};
  return r;
}

std::optional<gc::ReturnData> GameControllerApp::return_due(double now) {
  if (!return_address_ || now - last_return_ < config_.return_period) return std::nullopt;
  last_return_ = now;
  return return_data();
}

std::string GameControllerApp::health_detail(double now) const {
  std::ostringstream s;
  s << "taken=" << counters_.taken << " other_team=" << counters_.other_team;
  for (std::size_t i = 0; i < counters_.dropped.size(); ++i)
    s << ' ' << health_key(static_cast<gc::DropReason>(i)) << '=' << counters_.dropped[i];
  s << " returns=" << counters_.returns_sent << " returns_failed=" << counters_.returns_failed
    << " fused=" << counters_.fused_taken << " bad_fused=" << counters_.fused_dropped << " since_last=";
  if (view_.heard) {
    char age[32];
    std::snprintf(age, sizeof age, "%.1f", view_.packet_age(now));
    s << age;
  } else {
    s << "never";
  }
  return s.str();
}

std::string GameControllerApp::liveness(double now) const {
  if (!view_.heard)
    return "no GameController packet for team " + std::to_string(config_.team_number) + " yet";
  char text[96];
  if (view_.alive)
    std::snprintf(text, sizeof text, "GameController alive (%s)", gc::to_string(view_.state));
  else
    std::snprintf(text, sizeof text, "GameController silent for %.1f s", view_.packet_age(now));
  return text;
}

}  // namespace ilm
