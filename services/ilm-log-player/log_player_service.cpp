#include "log_player_service.hpp"

#include <spdlog/spdlog.h>

namespace ilm {

LogPlayerService::LogPlayerService(dds::Participant& participant, const dds::ServiceOptions& shared,
                                   std::unique_ptr<LogPlayer> log, const PlayOptions& options)
    : app_(participant, shared.process_name, shared.robot_id), player_(std::move(log)) {
  spdlog::info("playing {} ({} frames, {} odometry samples{}) as '{}' on domain {}", options.path,
               player_->frames(), player_->odometry_samples(),
               options.as_fast_as_possible ? ", as fast as possible" : "", shared.robot_id, shared.domain);
  player_->start(app_, options.as_fast_as_possible,
                 std::chrono::milliseconds(static_cast<long long>(options.wait_for_subscriber * 1000.0)));
}

void LogPlayerService::stop() {
  const bool played = player_->finished();
  player_->stop();
  app_.publish_health(msg::HEALTH_STOPPING, played ? "log played to its end" : "stopping");
  // The final counters reach the monitor, also after a run shorter than discovery takes; without
  // any health reader the exit waits this long.
  app_.flush_health(std::chrono::milliseconds(1500));
  spdlog::info("stopping after {} frames and {} odometry samples", app_.frames_published(),
               app_.odometry_published());
}

}  // namespace ilm
