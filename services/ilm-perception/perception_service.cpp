#include "perception_service.hpp"

#include <spdlog/spdlog.h>

namespace ilm {

PerceptionService::PerceptionService(dds::Participant& participant, const DetectionFilterConfig& filter,
                                     const PerceptionAppConfig& config, std::unique_ptr<Replay> replay,
                                     const ReplayOptions& options)
    : app_(participant, filter, config), replay_(std::move(replay)) {
  if (!replay_) {
    spdlog::info("filtering detections of '{}' on domain {}", config.robot_id, participant.domain_id());
    return;
  }
  spdlog::info("replaying {} ({} frames, {} odometry samples{}) as '{}' on domain {}", options.path,
               replay_->frames(), replay_->odometry_samples(),
               options.as_fast_as_possible ? ", as fast as possible" : "", config.robot_id,
               participant.domain_id());
  replay_->start(app_, options.as_fast_as_possible,
                 std::chrono::milliseconds(static_cast<long long>(options.wait_for_subscriber * 1000.0)));
}

void PerceptionService::stop() {
  const bool replay_done = replay_ && replay_->finished();
  if (replay_) replay_->stop();
  app_.publish_health(msg::HEALTH_STOPPING, replay_done ? "replay finished" : "stopping");
  app_.flush_health(std::chrono::milliseconds(500));  // the final counters reach the monitor
  spdlog::info("stopping after {} landmark frames", app_.frames_published());
}

}  // namespace ilm
