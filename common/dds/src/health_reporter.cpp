#include "ilm/dds/health_reporter.hpp"

#include <utility>

namespace ilm::dds {

HealthReporter::HealthReporter(Participant& participant, std::string process, std::string robot_id)
    : process_(std::move(process)), robot_id_(std::move(robot_id)), writer_(participant, "health") {}

void HealthReporter::publish(msg::HealthState state, const std::string& detail,
                             unsigned long long more_dropped) {
  writer_.write(make_health(process_, robot_id_, state, detail,
                            {received_.load(), published_.load(), dropped_.load() + more_dropped}));
}

void HealthReporter::flush(std::chrono::milliseconds timeout) {
  writer_.entity().wait_for_acknowledgments(timeout);
}

}  // namespace ilm::dds
