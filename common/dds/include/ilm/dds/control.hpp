#pragma once
// The `control` topic's commands (operator tools -> solvers): which solver is primary, where the
// robot is, relocalize. The topic is transient local, so a solver that starts while the sender
// still runs gets the last command; a set pose or relocalize that old is not applied again.

#include <string>

#include "ilm/core/model/pose2.hpp"
#include "ilm_msgs/ilm_msgs.h"

namespace ilm::dds {

/// [s] a CONTROL_SET_POSE or CONTROL_RELOCALIZE stamped longer ago than this is not applied.
constexpr double kMaxControlAge = 5.0;

/// A command for `robot_id`, stamped now.
msg::Control make_control(const std::string& robot_id, msg::ControlCommand command, const Pose2& pose = {},
                          const std::string& solver = "");
/// False for a set pose or relocalize older than kMaxControlAge at system time `now` [s].
bool control_is_current(const msg::Control& control, double now);

}  // namespace ilm::dds
