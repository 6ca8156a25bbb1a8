#pragma once
// The `game_state` sample (ilm-gamecontroller) in words: its enumerators' names and one line an
// operator reads (ilm-ctl status).

#include <optional>
#include <string>

#include "ilm/core/game/game_reactions.hpp"
#include "ilm_msgs/ilm_msgs.h"

namespace ilm::dds {

/// "initial", "ready", "set", "playing", "finished" ("?" for a value the IDL does not define).
const char* to_string(msg::GamePlayState state);
/// "normal", "penalty shoot-out", "extra time", "timeout".
const char* to_string(msg::GamePhase phase);
/// "none", "direct free kick", ..., "corner kick".
const char* to_string(msg::GameSetPlay set_play);
/// "none", "illegal positioning", "motion in set", ..., "substitute".
const char* to_string(msg::GamePenalty penalty);

/// One line, for example "team 7 player 3: playing (normal, second half), corner kick, kicking
/// team ours, 300 s left, score 2:1 against team 12; penalized: pushing, 25 s left; GameController
/// alive, packet 42 (v19) 0.3 s ago". The age is `now` [s since the epoch] minus the sample's
/// stamp (the packet's reception), so a sample read a while after its publication says its true age.
std::string describe(const msg::GameState& state, double now);

/// The sample as the core's game reactions take it (ilm/core/game/game_reactions.hpp); nullopt
/// while no packet was heard, while the GameController is silent (its last state is not news), and
/// for an enumerator this IDL does not define (a malformed sample: the caller counts it).
std::optional<GameView> game_view_from_msg(const msg::GameState& state);

}  // namespace ilm::dds
