#include "perception_service.hpp"

#include <spdlog/spdlog.h>

namespace ilm {

PerceptionService::PerceptionService(dds::Participant& participant, const DetectionFilterConfig& filter,
                                     const PerceptionAppConfig& config, ReplayOptions replay)
    : app_(participant, filter, config), replay_(std::move(replay.replay)) {
  if (replay_) {
    const mcap_log::McapLog& log = replay_->log();
    std::string from;
    for (const std::string& topic : log.frame_topics) from += (from.empty() ? "" : ", ") + topic;
    spdlog::info("replaying {} ({} records of robot '{}', frames from {}{}) as '{}' on domain {}",
                 replay.path, log.records.size(), log.robot_id, from,
                 replay.as_fast_as_possible ? ", as fast as possible" : "", config.robot_id,
                 participant.domain_id());
    if (log.truncation) spdlog::warn("{} (every complete message before it is replayed)", *log.truncation);
    if (log.malformed > 0)
      spdlog::warn("{}: {} messages did not decode, left out", replay.path, log.malformed);
    if (log.ros_dropped > 0)
      spdlog::warn("{}: {} ROS vision items refused (wrong frame, bad values: ilm_ros's drops)", replay.path,
                   log.ros_dropped);
    replay_->start(app_, replay.as_fast_as_possible,
                   std::chrono::milliseconds(static_cast<long long>(replay.wait_for_subscriber * 1000.0)));
    return;
  }
  spdlog::info("filtering detections and camera_detections of '{}' on domain {} ({})", config.robot_id,
               participant.domain_id(),
               config.robot ? "robot file given: head and torso angles accepted"
                            : "no robot file: camera frames need a whole camera pose");
}

void PerceptionService::stop() {
  const bool replayed = replay_ && replay_->finished();
  if (replay_) replay_->stop();
  app_.publish_health(msg::HEALTH_STOPPING, replayed ? "recording replayed to its end" : "stopping");
  app_.flush_health(std::chrono::milliseconds(500));  // the final counters reach the monitor
  spdlog::info("stopping after {} landmark frames", app_.frames_published());
}

}  // namespace ilm
