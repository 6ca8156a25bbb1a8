#include "ilm/sim/game_script_packets.hpp"

#include <algorithm>
#include <cmath>

namespace ilm::sim {
namespace {

gamecontroller::GameState packet_state(GameState s) {
  switch (s) {
    case GameState::Initial:
      return gamecontroller::GameState::kInitial;
    case GameState::Ready:
      return gamecontroller::GameState::kReady;
    case GameState::Set:
      return gamecontroller::GameState::kSet;
    case GameState::Playing:
      return gamecontroller::GameState::kPlaying;
    case GameState::Finished:
      return gamecontroller::GameState::kFinished;
  }
  return gamecontroller::GameState::kInitial;
}

/// Players per team in the packet: the Humanoid League's 4, or more when the script's robot needs it.
constexpr int kPlayersPerTeam = 4;

}  // namespace

gamecontroller::GameControlData GameScriptPackets::at(double t, std::uint8_t packet_number) const {
  using gamecontroller::GameControlData;
  GameControlData d;
  d.version = static_cast<std::uint8_t>(script_.version);
  d.packet_number = packet_number;
  d.players_per_team = static_cast<std::uint8_t>(std::max(kPlayersPerTeam, script_.player_number));
  GameState state = GameState::Initial;
  bool first_half = true;
  int penalty = 0;
  double half_clock_start = -1.0;  // [s] the half's first PLAYING; < 0 before it
  std::size_t penalty_event = 0;
  for (std::size_t k = 0; k < script_.events.size() && script_.events[k].t <= t; ++k) {
    const GameScriptEvent& e = script_.events[k];
    if (e.first_half && *e.first_half != first_half) {
      first_half = *e.first_half;
      half_clock_start = -1.0;
    }
    if (e.state) {
      state = *e.state;
      if (state == GameState::Playing && half_clock_start < 0.0) half_clock_start = e.t;
    }
    if (e.penalize != 0) {
      penalty = e.penalize;
      penalty_event = k;
    }
    if (e.unpenalize) penalty = 0;
  }
  d.state = packet_state(state);
  d.first_half = first_half;
  const double played = half_clock_start < 0.0 ? 0.0 : t - half_clock_start;
  d.secs_remaining =
      static_cast<std::int16_t>(std::clamp(std::ceil(script_.half_duration - played), 0.0, 32767.0));
  d.kicking_team = static_cast<std::uint8_t>(script_.team_number);
  const int own = first_half ? 0 : 1;
  d.teams[own].team_number = static_cast<std::uint8_t>(script_.team_number);
  d.teams[1 - own].team_number = static_cast<std::uint8_t>(script_.opponent_team_number);
  d.teams[1 - own].field_player_colour = 1;  // the two teams play in different colours
  d.teams[0].goalkeeper = d.teams[1].goalkeeper = 1;
  gamecontroller::RobotInfo& robot = d.teams[own].players[script_.player_number - 1];
  robot.penalty = static_cast<gamecontroller::Penalty>(penalty);
  if (penalty != 0) {
    // Counted down to the script's unpenalize (the GameController's clock runs down the same way).
    for (std::size_t k = penalty_event + 1; k < script_.events.size(); ++k)
      if (script_.events[k].unpenalize) {
        robot.secs_till_unpenalised =
            static_cast<std::uint8_t>(std::clamp(std::ceil(script_.events[k].t - t), 0.0, 255.0));
        break;
      }
  }
  return d;
}

}  // namespace ilm::sim
