#pragma once
// ilm-log-player's DDS side: a recorded log's frames go out on `detections` and its odometry on
// `odometry`, as one robot's, the way ilm-sim publishes them. The log's landmarks are in the body
// frame, so the player stands in for a camera at the body origin (ilm-sim's, and the identity
// camera pose of config/services/perception.yaml): ilm-perception then filters them as it filters
// a live robot's. `health` on request.

#include <atomic>
#include <chrono>
#include <string>
#include <vector>

#include "ilm/core/fusion/pose_ekf.hpp"
#include "ilm/core/model/landmark.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/health_reporter.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm {

class LogPlayerApp {
 public:
  LogPlayerApp(dds::Participant& participant, const std::string& process_name, const std::string& robot_id);

  /// Publishes one frame observed at `t` on `detections`; beyond the IDL's bound of items, the
  /// first ones only (the rest counted as dropped).
  void publish_frame(double t, unsigned long long frame_id, const std::vector<Observation>& landmarks);
  /// Publishes one odometry sample measured at `t` on `odometry`.
  void publish_odometry(double t, const Odometry& odometry);

  /// Publishes this process's `health`: published = samples written (frames and odometry, the
  /// split in detail), dropped = samples refused and landmarks beyond the IDL's bound.
  void publish_health(msg::HealthState state, const std::string& note);
  /// Waits until every matched health reader has the last health sample, so it survives our exit.
  void flush_health(std::chrono::milliseconds timeout) { health_.flush(timeout); }
  /// Waits up to `timeout` for a `detections` reader (ilm-perception); false when none matched.
  bool wait_for_subscriber(std::chrono::milliseconds timeout, const std::atomic<bool>& stop) const;

  unsigned long long frames_published() const { return frames_published_; }
  unsigned long long odometry_published() const { return odometry_published_; }

 private:
  std::string robot_id_;
  dds::HealthReporter health_;
  std::atomic<unsigned long long> frames_published_{0}, odometry_published_{0}, items_cut_{0};
  dds::Writer<msg::Detections, msg::DetectionsPubSubType> detections_;
  dds::Writer<msg::Odometry, msg::OdometryPubSubType> odometry_;
};

}  // namespace ilm
