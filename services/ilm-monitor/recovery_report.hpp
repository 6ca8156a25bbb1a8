#pragma once
// report.json's `recoveries`: after every unpenalize, kidnap and placement of the run, how long
// localization took to be back within 0.5 m and 10 degrees of the truth for good, and whether it
// took the mirror pose on the way (ilm/core/evaluation/recoveries.hpp). Needs the simulator's
// ground truth; empty without it.
//
// The events: an unpenalize is the arrival of the game_state that ends a penalty. Kidnaps and
// placements are jumps of the ground truth; a jump within kAnnounceDelay before a penalty starts
// (or while the robot is penalized) is its carry to the re-entry point, not an event (recovery
// counts from the unpenalize); a jump while the game is not PLAYING (within kAnnounceDelay of a
// state change, as the GameController sends its state twice a second) is a placement for a half,
// any other a kidnap.

#include <nlohmann/json.hpp>
#include <vector>

#include "ilm/core/evaluation/recoveries.hpp"
#include "monitor_app.hpp"

namespace ilm {

/// [s] how late game_state may tell what happened at a jump: the GameController's packet period
/// (0.5 s) and the way through ilm-gamecontroller.
inline constexpr double kAnnounceDelay = 1.0;

struct RecoveryEvents {
  std::vector<RecoveryEvent> events;
  /// When a penalized robot was carried off (its carry's jump, or the penalty's game_state when
  /// the truth shows none): an event's window ends there.
  std::vector<double> interruptions;
};
RecoveryEvents recovery_events(const MonitorSnapshot& snapshot);
nlohmann::json recoveries_report(const MonitorSnapshot& snapshot);

}  // namespace ilm
