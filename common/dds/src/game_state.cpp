#include "ilm/dds/game_state.hpp"

#include <cstdio>
#include <sstream>

#include "ilm/dds/convert.hpp"

namespace ilm::dds {

const char* to_string(msg::GamePlayState state) {
  switch (state) {
    case msg::GAME_INITIAL:
      return "initial";
    case msg::GAME_READY:
      return "ready";
    case msg::GAME_SET:
      return "set";
    case msg::GAME_PLAYING:
      return "playing";
    case msg::GAME_FINISHED:
      return "finished";
  }
  return "?";
}

const char* to_string(msg::GamePhase phase) {
  switch (phase) {
    case msg::GAME_PHASE_NORMAL:
      return "normal";
    case msg::GAME_PHASE_PENALTY_SHOOT:
      return "penalty shoot-out";
    case msg::GAME_PHASE_EXTRA_TIME:
      return "extra time";
    case msg::GAME_PHASE_TIMEOUT:
      return "timeout";
  }
  return "?";
}

const char* to_string(msg::GameSetPlay set_play) {
  switch (set_play) {
    case msg::SET_PLAY_NONE:
      return "none";
    case msg::SET_PLAY_DIRECT_FREE_KICK:
      return "direct free kick";
    case msg::SET_PLAY_INDIRECT_FREE_KICK:
      return "indirect free kick";
    case msg::SET_PLAY_PENALTY_KICK:
      return "penalty kick";
    case msg::SET_PLAY_THROW_IN:
      return "throw-in";
    case msg::SET_PLAY_GOAL_KICK:
      return "goal kick";
    case msg::SET_PLAY_CORNER_KICK:
      return "corner kick";
  }
  return "?";
}

const char* to_string(msg::GamePenalty penalty) {
  switch (penalty) {
    case msg::PENALTY_NONE:
      return "none";
    case msg::PENALTY_ILLEGAL_POSITIONING:
      return "illegal positioning";
    case msg::PENALTY_MOTION_IN_SET:
      return "motion in set";
    case msg::PENALTY_LOCAL_GAME_STUCK:
      return "local game stuck";
    case msg::PENALTY_INCAPABLE_ROBOT:
      return "incapable robot";
    case msg::PENALTY_PICK_UP:
      return "pick-up";
    case msg::PENALTY_BALL_HOLDING:
      return "ball holding";
    case msg::PENALTY_LEAVING_THE_FIELD:
      return "leaving the field";
    case msg::PENALTY_PLAYING_WITH_ARMS_HANDS:
      return "playing with arms or hands";
    case msg::PENALTY_PUSHING:
      return "pushing";
    case msg::PENALTY_SENT_OFF:
      return "sent off";
    case msg::PENALTY_SUBSTITUTE:
      return "substitute";
  }
  return "?";
}

std::string describe(const msg::GameState& s, double now) {
  std::ostringstream out;
  out << "team " << int(s.team_number()) << " player " << int(s.player_number()) << ": ";
  if (!s.heard()) {
    out << "no GameController packet yet";
    return out.str();
  }
  out << to_string(s.state()) << " (" << to_string(s.phase()) << ", " << (s.first_half() ? "first" : "second")
      << " half" << (s.stopped() ? ", clock stopped" : "") << ")";
  if (s.set_play() != msg::SET_PLAY_NONE) out << ", " << to_string(s.set_play());
  if (s.kicking_team() != 255) out << ", kicking team " << (s.our_kick_off() ? "ours" : "theirs");
  out << ", " << s.secs_remaining() << " s left, score " << int(s.own_score()) << ":"
      << int(s.opponent_score()) << " against team " << int(s.opponent_team_number()) << "; ";
  if (s.penalized())
    out << "penalized: " << to_string(s.penalty()) << ", " << int(s.secs_till_unpenalised()) << " s left";
  else
    out << "not penalized";
  char age[64];
  std::snprintf(age, sizeof age, " %.1f s ago", now - to_seconds(s.stamp()));
  out << "; GameController " << (s.gamecontroller_alive() ? "alive" : "SILENT") << ", packet "
      << int(s.packet_number()) << " (v" << int(s.version()) << ")" << age;
  return out.str();
}

std::optional<GameView> game_view_from_msg(const msg::GameState& s) {
  if (!s.heard() || !s.gamecontroller_alive()) return std::nullopt;
  GameView v;
  switch (s.state()) {
    case msg::GAME_INITIAL:
      v.state = GameState::Initial;
      break;
    case msg::GAME_READY:
      v.state = GameState::Ready;
      break;
    case msg::GAME_SET:
      v.state = GameState::Set;
      break;
    case msg::GAME_PLAYING:
      v.state = GameState::Playing;
      break;
    case msg::GAME_FINISHED:
      v.state = GameState::Finished;
      break;
    default:
      return std::nullopt;
  }
  switch (s.phase()) {
    case msg::GAME_PHASE_NORMAL:
      v.phase = GamePhase::Normal;
      break;
    case msg::GAME_PHASE_PENALTY_SHOOT:
      v.phase = GamePhase::PenaltyShootout;
      break;
    case msg::GAME_PHASE_EXTRA_TIME:
      v.phase = GamePhase::Overtime;
      break;
    case msg::GAME_PHASE_TIMEOUT:
      v.phase = GamePhase::Timeout;
      break;
    default:
      return std::nullopt;
  }
  if (static_cast<int>(s.penalty()) < static_cast<int>(msg::PENALTY_NONE) ||
      static_cast<int>(s.penalty()) > static_cast<int>(msg::PENALTY_SUBSTITUTE))
    return std::nullopt;
  v.first_half = s.first_half();
  v.penalized = s.penalty() != msg::PENALTY_NONE;
  v.penalty_in_place = s.penalty() == msg::PENALTY_MOTION_IN_SET;
  v.our_shot = s.our_kick_off();  // in the shoot-out the kicking team takes the shot
  return v;
}

}  // namespace ilm::dds
