#pragma once
// How fast localization recovers after the game or a person moved the robot: for each event of a
// run (an unpenalize, a kidnap, a placement for a half), the time from the event to the first
// fused pose within tolerance of the truth that stays within it until the next event (but for
// excursions shorter than RecoveryTolerance::max_excursion), and whether
// a mirror pose (through the centre spot: the field's symmetry, paper "Global Localization") was
// ever taken on the way. The monitor's report.json `recoveries` (docs/services.md); pure C++.
//
// Kidnaps and placements are not announced: they are found in the ground truth as jumps no walk
// explains (find_truth_jumps). A jump while the robot is penalized is its carry to the re-entry
// point and no event of its own: recovery then counts from the unpenalize.

#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ilm/core/model/pose2.hpp"

namespace ilm {

struct RecoveryTolerance {
  double position = 0.5;                 ///< [m]
  double heading = 10.0 * M_PI / 180.0;  ///< [rad]
  /// [s] once back, a stretch outside the tolerance this short does not undo the recovery: the
  /// fused heading lags a robot turning at a corner by a few degrees for a few frames, which is
  /// tracking error, not a robot that is lost again. 0 = every state must stay within.
  double max_excursion = 0.5;
};

enum class RecoveryEventKind { Unpenalized, Kidnapped, Placed };
const char* to_string(RecoveryEventKind kind);

struct RecoveryEvent {
  double time = 0.0;  ///< [s] the clock of the stamps
  RecoveryEventKind kind = RecoveryEventKind::Kidnapped;
};

struct Recovery {
  RecoveryEvent event;
  double window_end = 0.0;                ///< [s] the next event, or the end of the data
  std::optional<double> recovered_after;  ///< [s] from the event; nullopt: not within the window
  /// A fused pose at the truth's mirror (within 3 times the tolerance, and nearer it than the truth)
  bool mirror_taken = false;
  int fused_states = 0;  ///< localized fused states compared in the window
};

/// Stamps [ms] of ground-truth samples that jump from the one before: farther (or more turned)
/// than `max_speed` [m/s] (`max_turn_rate` [rad/s]) explains over the time between them, plus a
/// margin for one sample's step.
std::vector<double> find_truth_jumps(const std::map<std::int64_t, Pose2>& truth, double max_speed = 3.0,
                                     double max_turn_rate = 8.0);

/// The recovery after each of `events` (ascending time). `truth` and `fused` by stamp [ms]
/// (fused: localized states only); a fused state is compared with the truth at its stamp. An
/// event's window ends at the next event or at the first of `interruptions` after it (times [s]
/// from which being off the truth is expected: a penalized robot carried off while fusion holds).
std::vector<Recovery> measure_recoveries(const std::map<std::int64_t, Pose2>& truth,
                                         const std::map<std::int64_t, Pose2>& fused,
                                         const std::vector<RecoveryEvent>& events,
                                         const std::vector<double>& interruptions = {},
                                         const RecoveryTolerance& tolerance = {});

}  // namespace ilm
