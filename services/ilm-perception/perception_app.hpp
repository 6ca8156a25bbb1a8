#pragma once
// ilm-perception's DDS side: `detections` (camera frame) of one robot in, the core's DetectionFilter
// (camera-to-body transform, sanity checks, confidence and range filters, frame order), `landmarks`
// (body frame) out with the frame's stamp, frame_id and robot_id, `health` on request.

#include <chrono>
#include <mutex>
#include <string>
#include <vector>

#include "ilm/core/tracking/detection_filter.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/health_reporter.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm {

struct PerceptionAppConfig {
  std::string robot_id = "robot1";
  std::string process_name = "ilm-perception";
};

class PerceptionApp {
 public:
  PerceptionApp(dds::Participant& participant, const DetectionFilterConfig& filter_config,
                const PerceptionAppConfig& config);

  /// Publishes this process's `health` sample (counters since start, per-reason drops in detail).
  void publish_health(msg::HealthState state, const std::string& note);
  /// Waits until every matched health reader has the last health sample, so it survives our exit.
  void flush_health(std::chrono::milliseconds timeout) { health_.flush(timeout); }

  unsigned long long frames_published() const { return health_.published(); }

 private:
  void on_detections(const msg::Detections& sample);
  void publish_frame(const msg::TimeStamp& stamp, unsigned long long frame_id,
                     const std::vector<Observation>& landmarks);
  std::string detail_locked() const;

  PerceptionAppConfig config_;
  std::mutex mutex_;  // guards the filter and the scratch buffer (the listener's and the main thread)
  DetectionFilter filter_;
  std::vector<Observation> observations_;
  dds::HealthReporter health_;  ///< received and published: frames
  dds::Writer<msg::Landmarks, msg::LandmarksPubSubType> landmarks_;
  // Reader last: destroyed first, so no callback runs into a half-destroyed app.
  dds::Reader<msg::Detections, msg::DetectionsPubSubType> detections_;
};

}  // namespace ilm
