#pragma once
// ilm-perception's DDS side. Two inputs of one robot: `detections` (metric points in the camera
// frame, the core's DetectionFilter turns them into the body frame), and `camera_detections`
// (pixels, the camera's model and pose; projected onto the field by ilm_camera's FrameProjector,
// each point with its covariance, then through the same filter in the body frame). Out:
// `landmarks` (body frame, with each point's covariance when known) with the frame's stamp,
// frame_id and robot_id, and `health` on request.

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ilm/camera/camera_frame.hpp"
#include "ilm/core/tracking/detection_filter.hpp"
#include "ilm/dds/camera_convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/health_reporter.hpp"
#include "ilm/recording/jsonl_log.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm {

struct PerceptionAppConfig {
  std::string robot_id = "robot1";
  std::string process_name = "ilm-perception";
  /// The projection of camera frames: limits, pixel sigma, the camera orientation's sigmas.
  camera::ProjectionConfig projection;
  /// The robot file's chain and camera (--robot FILE): needed for frames that give head and torso
  /// angles instead of T_body_camera; without it those frames are refused and counted.
  std::optional<camera::RobotDescription> robot;
  /// --replay: the frames come from a recording (replay_frame), not from `detections` and
  /// `camera_detections`, which are then not read; the recording's odometry goes out on `odometry`.
  bool replay = false;
};

/// What became of the `camera_detections` frames, beside the projection's per-pixel counts.
struct CameraFrameTotals {
  unsigned long long frames = 0;  ///< received
  std::array<unsigned long long, dds::kCameraSampleFaultCount> malformed{};
  unsigned long long no_robot = 0;  ///< head and torso angles without --robot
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

  /// --replay: one recorded frame of body-frame landmarks, or of pixels (projected first), through
  /// the same filter as a live one, published on `landmarks` with its recorded stamp.
  void replay_frame(const recording::FrameRecord& frame, unsigned long long frame_id);
  void replay_camera_frame(const recording::CameraFrameRecord& frame, unsigned long long frame_id);
  /// --replay: one recorded odometry sample on `odometry` (the robot that measured it is not there).
  void replay_odometry(const recording::OdometryRecord& odometry);
  /// --replay: waits up to `timeout` for a `landmarks` reader; false when none matched.
  bool wait_for_subscriber(std::chrono::milliseconds timeout, const std::atomic<bool>& stop) const;

 private:
  void on_detections(const msg::Detections& sample);
  void on_camera_detections(const msg::CameraDetections& sample);
  /// Filters the body- or camera-frame observations_ of a frame observed at `stamp` and publishes
  /// the accepted frame. Under mutex_.
  void filter_and_publish_locked(const msg::TimeStamp& stamp, unsigned long long frame_id,
                                 DetectionFrame frame);
  /// The pixels of camera_frame_ projected into observations_, filtered and published. Under mutex_.
  void project_and_publish_locked(const msg::TimeStamp& stamp, unsigned long long frame_id);
  void publish_frame(const msg::TimeStamp& stamp, unsigned long long frame_id,
                     const std::vector<Observation>& landmarks);
  std::string detail_locked() const;
  unsigned long long camera_dropped_locked() const;

  PerceptionAppConfig config_;
  std::mutex mutex_;  // guards the filter, the projector and the scratch buffers (listeners, main thread)
  DetectionFilter filter_;
  camera::FrameProjector projector_;
  camera::CameraFrame camera_frame_;  // scratch
  CameraFrameTotals camera_totals_;
  std::vector<Observation> observations_;
  dds::HealthReporter health_;  ///< received and published: frames
  dds::Writer<msg::Landmarks, msg::LandmarksPubSubType> landmarks_;
  std::optional<dds::Writer<msg::Odometry, msg::OdometryPubSubType>> odometry_;  // --replay only
  // Readers last: destroyed first, so no callback runs into a half-destroyed app. Not with --replay.
  std::optional<dds::Reader<msg::Detections, msg::DetectionsPubSubType>> detections_;
  std::optional<dds::Reader<msg::CameraDetections, msg::CameraDetectionsPubSubType>> camera_detections_;
};

}  // namespace ilm
