#pragma once
// The GameController's packets (RoboCupGameControlData, ilm/gamecontroller/packets.hpp) of a game
// script (ilm/config/game_script.hpp) at a simulation time: what a GameController that the
// referees drive through the script would broadcast. ilm-sim --gamecontroller sends them.
//
// The packets follow the script as a GameController does: the state, the half, this robot's
// penalty with its seconds till unpenalised (counted down to the script's unpenalize), the
// half's clock from its first PLAYING. teams[0] is the team on the left goal's side: the script's
// team in the first half, the opponent in the second (the sides swap at half-time; a robot must
// find its team by number). A `move` changes nothing in the packets: it is a kidnap.

#include <cstdint>

#include "ilm/config/game_script.hpp"
#include "ilm/gamecontroller/packets.hpp"

namespace ilm::sim {

class GameScriptPackets {
 public:
  explicit GameScriptPackets(GameScript script) : script_(std::move(script)) {}

  /// The packet at simulation time t [s] with this packet number.
  gamecontroller::GameControlData at(double t, std::uint8_t packet_number) const;
  const GameScript& script() const { return script_; }

 private:
  GameScript script_;
};

}  // namespace ilm::sim
