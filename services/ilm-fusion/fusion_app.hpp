#pragma once
// ilm-fusion's DDS side: `odometry` and `pose_estimate` in, through the core's DelayedFusion (EKF
// on the paper's motion model, "Filtering", with replay of late estimates), `fused_state` out on
// every odometry sample, `health` on request. Everything that arrives is checked by the core;
// malformed, stale and out-of-buffer samples are dropped and counted, never fused.

#include <atomic>
#include <mutex>
#include <optional>
#include <string>

#include "ilm/core/delayed_fusion.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm {

struct FusionAppConfig {
  std::string robot_id = "robot1";
  std::string process_name = "ilm-fusion";
  double buffer_seconds = 2.0;  ///< [s] odometry history for replaying late estimates
};

class FusionApp {
 public:
  /// Starts in the resume window: it reads the transient-local `fused_state` of its robot (the
  /// last sample of a previous instance, while that one's writer still holds it) and fuses
  /// odometry, but has no fused_state writer yet, so that it cannot read its own samples.
  FusionApp(dds::Participant& participant, const EkfConfig& ekf_config, const FusionAppConfig& config);
  /// True while the resume window should stay open: a fused_state writer (a previous instance) is
  /// matched, but its state has not arrived yet, or this process's odometry has not.
  bool previous_state_pending() const;
  /// Ends the resume window: from here on, fused_state is published and no longer read.
  void close_resume_window();

  /// Publishes this process's `health` sample (counters since start).
  void publish_health(msg::HealthState state, const std::string& detail);

  bool resumed() const;
  unsigned long long published() const { return published_; }

 private:
  void on_previous(const msg::FusedState& previous);
  void on_odometry(const msg::Odometry& sample);
  void on_estimate(const msg::PoseEstimate& sample);
  msg::FusedState fused_state() const;  // with mutex_ held

  FusionAppConfig config_;
  dds::Participant& participant_;
  mutable std::mutex mutex_;  // guards fusion_ and the last-estimate fields (two listener threads)
  DelayedFusion fusion_;
  std::string last_solver_;
  msg::TimeStamp last_estimate_stamp_;
  unsigned long long last_frame_id_ = 0;
  bool resuming_ = true;
  bool resumed_ = false;
  bool odometry_seen_ = false;
  std::atomic<unsigned long long> received_{0}, published_{0}, dropped_{0};
  std::atomic<unsigned long long> applied_{0}, gated_{0}, ignored_{0}, too_old_{0};
  // Created when the resume window closes, so that the window's reader only matches other writers.
  std::optional<dds::Writer<msg::FusedState, msg::FusedStatePubSubType>> fused_;
  dds::Writer<msg::Health, msg::HealthPubSubType> health_;
  // Readers last: they are destroyed first, so no callback runs into a half-destroyed app.
  dds::Reader<msg::PoseEstimate, msg::PoseEstimatePubSubType> estimates_;
  dds::Reader<msg::Odometry, msg::OdometryPubSubType> odometry_;
  std::optional<dds::Reader<msg::FusedState, msg::FusedStatePubSubType>> previous_;
};

}  // namespace ilm
