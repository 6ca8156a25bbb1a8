#pragma once
// Where the teammates stand, as far as a robot may rely on it: the positions of those teammates
// whose shared pose is localized and sharp. The tracker uses them to tell a relocalization's pose
// from its mirror (Tracker::set_teammates(): two robots do not stand in one place), so a vague
// teammate (just resumed, dead-reckoning) must not count: its error would decide for the robot.

#include <Eigen/Core>
#include <vector>

#include "ilm/core/team/teammate_table.hpp"

namespace ilm {

struct StandingTeammatesConfig {
  /// [m] RMS of the x and y standard deviations of the teammate's shared covariance, at most
  double max_position_sigma = 0.15;
  double max_age = 0.3;  ///< [s] of its newest pose: a walking teammate moves 0.1 m in 0.3 s
};

/// The positions of the teammates in `teammates` that are localized, finite and sharp, and fresh.
std::vector<Eigen::Vector2d> standing_teammates(const std::vector<Teammate>& teammates,
                                                const StandingTeammatesConfig& config = {});

}  // namespace ilm
