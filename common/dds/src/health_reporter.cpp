#include "ilm/dds/health_reporter.hpp"

#include <algorithm>
#include <thread>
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
  // A process that ends soon after it started (a short log played as fast as possible: 0.15 s)
  // may not have matched the monitor's reader yet, and waiting for the acknowledgments of no
  // reader returns at once: the last sample would die with the process. So first a reader.
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (writer_.matched() == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // a poll: matching has no event here
  writer_.entity().wait_for_acknowledgments(std::max(
      std::chrono::nanoseconds(0), std::chrono::nanoseconds(deadline - std::chrono::steady_clock::now())));
}

}  // namespace ilm::dds
