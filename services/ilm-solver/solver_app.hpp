#pragma once
// ilm-solver's DDS side: `landmarks` in, the latest `fused_state` as the guess, ILM through the
// core's Tracker (global localization when there is no fused state or the robot is lost, outlier
// dropping), `pose_estimate` out for every frame (with its status), `health` on request.

#include <atomic>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ilm/core/tracker.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm {

struct SolverAppConfig {
  std::string robot_id = "robot1";
  std::string solver_name = "ilm";  ///< the `solver` field of pose_estimate
  std::string process_name = "ilm-solver";
};

class SolverApp {
 public:
  SolverApp(dds::Participant& participant, const FieldMap& map, const IlmConfig& solver_config,
            const TrackerConfig& tracker_config, const SolverAppConfig& config);

  /// Publishes this process's `health` sample (counters since start).
  void publish_health(msg::HealthState state, const std::string& detail);

  unsigned long long frames_solved() const { return published_; }

 private:
  void on_landmarks(const msg::Landmarks& sample);
  void on_fused_state(const msg::FusedState& sample);
  bool off_timeline(double t);  // with mutex_ held

  /// [s] a frame stamped this long after the last solved one is off its timeline (a bogus stamp).
  static constexpr double kMaxFrameGap = 2.0;
  /// Frames in a row off the timeline (before the last solved one, or too far after it) after
  /// which their timeline is taken.
  static constexpr int kNewTimelineAfter = 10;
  /// [s] a fused state older than this (against the frame's stamp) is not taken as the guess;
  /// fusion publishes at 100 Hz, so only a stopped fusion falls this far behind.
  static constexpr double kMaxPriorAge = 0.3;
  /// [m], [rad] a fused state less certain than this is not taken as the guess either.
  static constexpr double kMaxPriorPositionSigma = 0.5, kMaxPriorHeadingSigma = 0.5;

  SolverAppConfig config_;
  Tracker tracker_;
  std::mutex mutex_;               // guards the tracker and the prior (two listener threads)
  std::optional<Pose2> prior_;     ///< the latest localized fused state of this robot
  double prior_time_ = 0.0;        ///< [s] its stamp
  double last_frame_time_ = -1.0;  ///< [s] stamp of the last frame solved
  int off_timeline_in_a_row_ = 0;
  std::vector<Observation> observations_;
  std::atomic<unsigned long long> received_{0}, published_{0}, dropped_{0};
  dds::Writer<msg::PoseEstimate, msg::PoseEstimatePubSubType> estimates_;
  dds::Writer<msg::Health, msg::HealthPubSubType> health_;
  // Readers last: they are destroyed first, so no callback runs into a half-destroyed app.
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused_;
  dds::Reader<msg::Landmarks, msg::LandmarksPubSubType> landmarks_;
};

}  // namespace ilm
