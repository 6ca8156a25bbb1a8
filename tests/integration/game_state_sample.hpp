#pragma once
// A `game_state` sample as ilm-gamecontroller publishes it while its GameController is heard: what
// the solver and fusion tests send to drive their process through a game.

#include <string>

#include "ilm/dds/convert.hpp"
#include "ilm_msgs/ilm_msgs.h"

namespace ilm::test {

inline msg::GameState heard_game_state(const std::string& robot_id, msg::GamePlayState state,
                                       msg::GamePenalty penalty) {
  msg::GameState g;
  g.robot_id(robot_id);
  g.stamp(dds::to_stamp(dds::now_seconds()));
  g.heard(true);
  g.gamecontroller_alive(true);
  g.state(state);
  g.first_half(true);
  g.penalty(penalty);
  g.penalized(penalty != msg::PENALTY_NONE);
  return g;
}

}  // namespace ilm::test
