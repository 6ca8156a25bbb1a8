#include "ilm/dds/health.hpp"

#include "ilm/dds/convert.hpp"

namespace ilm::dds {

msg::Health make_health(const std::string& process, const std::string& robot_id, msg::HealthState state,
                        const std::string& detail, const HealthCounters& counters) {
  msg::Health h;
  h.process(process);
  h.robot_id(robot_id);
  h.stamp(to_stamp(now_seconds()));
  h.state(state);
  h.detail(detail.substr(0, 511));
  h.received(counters.received);
  h.published(counters.published);
  h.dropped(counters.dropped);
  return h;
}

}  // namespace ilm::dds
