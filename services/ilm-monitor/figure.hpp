#pragma once
// trajectory.png: the field's lines, the true trajectory, the fused one and odometry-only dead
// reckoning from the first true pose (how far odometry alone drifts: what ILM corrects). With a
// team (snapshot.team_robots not empty), every robot's true track and team/pose track instead,
// each robot in its own colour, beside the monitored robot's odometry-only track.

#include <string>
#include <vector>

#include "ilm/core/model/field_map.hpp"
#include "monitor_app.hpp"

namespace ilm {

/// Odometry integrated from the first ground-truth pose (stamp order), as (x, y) points.
std::vector<Pose2> dead_reckoning(const MonitorSnapshot& snapshot);

/// Draws the figure and writes it to `path`; false when OpenCV could not write it. `monitored`
/// names the --robot-id in the team figure's legend.
bool write_trajectory_figure(const std::string& path, const FieldDimensions& field,
                             const MonitorSnapshot& snapshot, const std::string& monitored = "");

}  // namespace ilm
