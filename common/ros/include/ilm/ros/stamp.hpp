#pragma once
// builtin_interfaces/Time: the same {int32 sec, uint32 nanosec} as our TimeStamp.

#include "ilm/ros/types.hpp"

namespace ilm::ros {

/// A stamp any ROS clock can give: sec >= 0, nanosec < 1e9.
inline bool is_valid(const Time& stamp) {
  return stamp.sec() >= 0 && stamp.nanosec() < 1000000000u;
}

inline Time make_time(int sec, unsigned nanosec) {
  Time t;
  t.sec(sec);
  t.nanosec(nanosec);
  return t;
}

}  // namespace ilm::ros
