#pragma once
// ilm-log-player as a service of the shared skeleton (ilm/dds/service.hpp): the log played on its
// own thread, `health` once a second, and the end of the log ending the process.

#include <chrono>
#include <memory>
#include <string>

#include "ilm/dds/service.hpp"
#include "log_player.hpp"
#include "log_player_app.hpp"

namespace ilm {

struct PlayOptions {
  std::string path;
  bool as_fast_as_possible = false;
  double wait_for_subscriber = 2.0;  ///< [s] for a `detections` reader before the first record
};

class LogPlayerService : public dds::ServiceApplication {
 public:
  /// `log`: the log already read; its playing starts here.
  LogPlayerService(dds::Participant& participant, const dds::ServiceOptions& shared,
                   std::unique_ptr<LogPlayer> log, const PlayOptions& options);
  void stop() override;

 private:
  // Short ticks so that the end of the log is noticed quickly; health stays at one per second.
  std::chrono::milliseconds tick_period() const override { return std::chrono::milliseconds(50); }
  bool tick() override { return !player_->finished(); }
  void publish_health() override { app_.publish_health(msg::HEALTH_OK, "playing"); }

  LogPlayerApp app_;
  std::unique_ptr<LogPlayer> player_;  // after the app it feeds: its thread is joined first
};

}  // namespace ilm
