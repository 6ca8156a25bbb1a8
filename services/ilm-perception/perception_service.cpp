#include "perception_service.hpp"

#include <spdlog/spdlog.h>

namespace ilm {

PerceptionService::PerceptionService(dds::Participant& participant, const DetectionFilterConfig& filter,
                                     const PerceptionAppConfig& config)
    : app_(participant, filter, config) {
  spdlog::info("filtering detections and camera_detections of '{}' on domain {} ({})", config.robot_id,
               participant.domain_id(),
               config.robot ? "robot file given: head and torso angles accepted"
                            : "no robot file: camera frames need a whole camera pose");
}

void PerceptionService::stop() {
  app_.publish_health(msg::HEALTH_STOPPING, "stopping");
  app_.flush_health(std::chrono::milliseconds(500));  // the final counters reach the monitor
  spdlog::info("stopping after {} landmark frames", app_.frames_published());
}

}  // namespace ilm
