#pragma once
// ilm-perception's DDS side: `detections` (camera frame) of one robot in, the core's DetectionFilter
// (camera-to-body transform, sanity checks, confidence and range filters, frame order), `landmarks`
// (body frame) out with the frame's stamp, frame_id and robot_id, `health` on request. A replayed log
// feeds frames (already in the body frame) and odometry through the same app.

#include <atomic>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ilm/core/fusion/pose_ekf.hpp"
#include "ilm/core/tracking/detection_filter.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/health_reporter.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm {

struct PerceptionAppConfig {
  std::string robot_id = "robot1";
  std::string process_name = "ilm-perception";
  bool read_detections = true;  ///< false while replaying a log: the log is the only input
};

class PerceptionApp {
 public:
  PerceptionApp(dds::Participant& participant, const DetectionFilterConfig& filter_config,
                const PerceptionAppConfig& config);

  /// Filters one frame of this robot observed at `t` and publishes what is kept on `landmarks`.
  void process_frame(double t, unsigned long long frame_id, const std::vector<Observation>& detections,
                     DetectionFrame frame);
  /// Republishes one odometry sample (from a replayed log) on `odometry`.
  void publish_odometry(double t, const Odometry& odometry);

  /// Publishes this process's `health` sample (counters since start, per-reason drops in detail).
  void publish_health(msg::HealthState state, const std::string& note);
  /// Waits until every matched health reader has the last health sample, so it survives our exit.
  void flush_health(std::chrono::milliseconds timeout) { health_.flush(timeout); }
  /// Waits up to `timeout` for a `landmarks` reader; false when none matched.
  bool wait_for_subscriber(std::chrono::milliseconds timeout, const std::atomic<bool>& stop) const;

  unsigned long long frames_published() const { return health_.published(); }

 private:
  void on_detections(const msg::Detections& sample);
  void publish_frame(const msg::TimeStamp& stamp, unsigned long long frame_id,
                     const std::vector<Observation>& landmarks);
  std::string detail_locked() const;

  PerceptionAppConfig config_;
  std::mutex mutex_;  // guards the filter and the scratch buffer (listener and replay threads)
  DetectionFilter filter_;
  std::vector<Observation> observations_;
  std::atomic<unsigned long long> odometry_published_{0};
  dds::HealthReporter health_;  ///< received and published: frames (odometry only in the detail)
  dds::Writer<msg::Landmarks, msg::LandmarksPubSubType> landmarks_;
  dds::Writer<msg::Odometry, msg::OdometryPubSubType> odometry_;
  // Reader last: destroyed first, so no callback runs into a half-destroyed app.
  std::optional<dds::Reader<msg::Detections, msg::DetectionsPubSubType>> detections_;
};

}  // namespace ilm
