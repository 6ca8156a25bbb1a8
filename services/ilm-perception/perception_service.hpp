#pragma once
// ilm-perception as a service of the shared skeleton (ilm/dds/service.hpp): the app (filtering
// `detections` or, with a log, a replay's frames) with `health` once a second, and the end of a
// replay ending the process.

#include <chrono>
#include <memory>
#include <string>

#include "ilm/dds/service.hpp"
#include "perception_app.hpp"
#include "replay.hpp"

namespace ilm {

struct ReplayOptions {
  std::string path;  ///< empty: read `detections`, no replay
  bool as_fast_as_possible = false;
  double wait_for_subscriber = 2.0;  ///< [s] for a landmarks reader before the first record
};

class PerceptionService : public dds::ServiceApplication {
 public:
  /// `replay`: the log already read (nullptr: filter `detections`); started here.
  PerceptionService(dds::Participant& participant, const DetectionFilterConfig& filter,
                    const PerceptionAppConfig& config, std::unique_ptr<Replay> replay,
                    const ReplayOptions& options);
  void stop() override;

 private:
  // Short ticks so that the end of a replay is noticed quickly; health stays at one per second.
  std::chrono::milliseconds tick_period() const override { return std::chrono::milliseconds(50); }
  bool tick() override { return !(replay_ && replay_->finished()); }
  void publish_health() override { app_.publish_health(msg::HEALTH_OK, "running"); }

  PerceptionApp app_;
  std::unique_ptr<Replay> replay_;  // after the app it feeds: its thread is joined first
};

}  // namespace ilm
