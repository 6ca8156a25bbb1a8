#include "perception_service.hpp"

#include <spdlog/spdlog.h>

namespace ilm {

PerceptionService::PerceptionService(dds::Participant& participant, const DetectionFilterConfig& filter,
                                     const PerceptionAppConfig& config)
    : app_(participant, filter, config) {
  spdlog::info("filtering detections of '{}' on domain {}", config.robot_id, participant.domain_id());
}

void PerceptionService::stop() {
  app_.publish_health(msg::HEALTH_STOPPING, "stopping");
  app_.flush_health(std::chrono::milliseconds(500));  // the final counters reach the monitor
  spdlog::info("stopping after {} landmark frames", app_.frames_published());
}

}  // namespace ilm
