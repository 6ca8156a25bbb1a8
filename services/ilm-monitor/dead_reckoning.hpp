#pragma once
// The odometry-only track the monitor draws (trajectory.png, the live view): the robot's
// odometry integrated with the filter's motion model (paper, "Filtering"; apply_motion), from a
// start pose, one sample at a time.

#include "ilm/core/amcl/amcl.hpp"

namespace ilm {

/// Moves `pose` by `u` over `dt` [s]; a gap of half a second or more (a restarted simulator, a
/// clock step) is stepped across, not integrated as one sample over seconds. False when skipped.
inline bool dead_reckon(Pose2& pose, const Odometry& u, double dt) {
  if (!(dt > 0.0 && dt < 0.5)) return false;
  pose = apply_motion(pose, u, dt);
  return true;
}

}  // namespace ilm
