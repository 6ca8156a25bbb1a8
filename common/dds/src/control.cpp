#include "ilm/dds/control.hpp"

#include <cmath>

#include "ilm/dds/convert.hpp"

namespace ilm::dds {

msg::Control make_control(const std::string& robot_id, msg::ControlCommand command, const Pose2& pose,
                          const std::string& solver) {
  msg::Control c;
  c.robot_id(robot_id);
  c.stamp(to_stamp(now_seconds()));
  c.command(command);
  c.pose(to_msg(pose));
  c.solver(solver);
  return c;
}

bool control_is_current(const msg::Control& control, double now) {
  if (control.command() == msg::CONTROL_SWAP_SOLVER) return true;  // a state, not an event
  const double age = now - to_seconds(control.stamp());
  return std::isfinite(age) && age <= kMaxControlAge;
}

}  // namespace ilm::dds
