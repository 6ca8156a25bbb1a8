#pragma once
// ilm-gamecontroller as a component (ilm/dds/service.hpp): its options and how its service is
// made, for its own executable (main.cpp) and for ilm-node (services/ilm-node).

#include "ilm/dds/service.hpp"

namespace ilm {

/// "gamecontroller": the GameController's packets -> game_state, fused_state -> return packets.
dds::Component gamecontroller_component();

}  // namespace ilm
