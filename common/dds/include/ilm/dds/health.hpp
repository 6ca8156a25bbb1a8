#pragma once
// The `health` sample every process publishes: who, in which state, and
// its sample counters, stamped now.

#include <string>

#include "ilm_msgs/ilm_msgs.h"

namespace ilm::dds {

struct HealthCounters {
  unsigned long long received = 0;   ///< samples taken in
  unsigned long long published = 0;  ///< samples sent
  unsigned long long dropped = 0;    ///< malformed or rejected samples
};

/// A `health` sample stamped with the current time; `detail` is cut to the IDL's 511 characters.
msg::Health make_health(const std::string& process, const std::string& robot_id, msg::HealthState state,
                        const std::string& detail, const HealthCounters& counters);

}  // namespace ilm::dds
