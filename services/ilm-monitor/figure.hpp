#pragma once
// trajectory.png: the field's lines, the true trajectory, the fused one and odometry-only dead
// reckoning from the first true pose (how far odometry alone drifts: what ILM corrects).

#include <string>

#include "ilm/core/field_map.hpp"
#include "monitor_app.hpp"

namespace ilm {

/// Odometry integrated from the first ground-truth pose (stamp order), as (x, y) points.
std::vector<Pose2> dead_reckoning(const MonitorSnapshot& snapshot);

/// Draws the figure and writes it to `path`; false when OpenCV could not write it.
bool write_trajectory_figure(const std::string& path, const FieldDimensions& field,
                             const MonitorSnapshot& snapshot);

}  // namespace ilm
