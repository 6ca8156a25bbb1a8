#pragma once
// ilm-perception as a service of the shared skeleton (ilm/dds/service.hpp): the app filtering
// `detections`, with `health` once a second.

#include <memory>

#include "ilm/dds/service.hpp"
#include "mcap_replay.hpp"
#include "perception_app.hpp"

namespace ilm {

/// --replay: the recording already read, and how to play it.
struct ReplayOptions {
  std::unique_ptr<McapReplay> replay;
  std::string path;
  bool as_fast_as_possible = false;
  double wait_for_subscriber = 2.0;  ///< [s] for a `landmarks` reader before the first record
};

class PerceptionService : public dds::ServiceApplication {
 public:
  /// With `replay.replay`, the recording's frames instead of `detections` (config.replay must be set).
  PerceptionService(dds::Participant& participant, const DetectionFilterConfig& filter,
                    const PerceptionAppConfig& config, ReplayOptions replay = {});
  void stop() override;

 private:
  // With a replay: short ticks so that its end is noticed quickly (the process then exits).
  std::chrono::milliseconds tick_period() const override {
    return replay_ ? std::chrono::milliseconds(50) : std::chrono::seconds(1);
  }
  bool tick() override { return !replay_ || !replay_->finished(); }
  void publish_health() override { app_.publish_health(msg::HEALTH_OK, replay_ ? "replaying" : "running"); }

  PerceptionApp app_;
  std::unique_ptr<McapReplay> replay_;  // after the app it feeds: its thread is joined first
};

}  // namespace ilm
