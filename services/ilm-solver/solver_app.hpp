#pragma once
// ilm-solver's DDS side: `landmarks` in, the latest `fused_state` as the guess, ILM through the
// core's Tracker (global localization when there is no fused state or the robot is lost, outlier
// dropping), `pose_estimate` out for every frame (with its status), `health` on request. On
// `control`: CONTROL_SWAP_SOLVER sets its writer's ownership strength (dds/ownership.hpp),
// CONTROL_SET_POSE puts the tracker at the pose, CONTROL_RELOCALIZE starts it afresh.

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ilm/core/frame_timeline.hpp"
#include "ilm/core/tracker.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/fused_prior.hpp"
#include "ilm/dds/ownership.hpp"
#include "ilm/dds/primary_watch.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm {

struct SolverAppConfig {
  std::string robot_id = "robot1";
  std::string solver_name = "ilm";  ///< the `solver` field of pose_estimate
  std::string process_name = "ilm-solver";
  int strength = 20;  ///< rank of its pose_estimate writer among the solvers (dds/ownership.hpp)
};

class SolverApp {
 public:
  SolverApp(dds::Participant& participant, const FieldMap& map, const IlmConfig& solver_config,
            const TrackerConfig& tracker_config, const SolverAppConfig& config);

  /// Publishes this process's `health` sample (counters since start).
  void publish_health(msg::HealthState state, const std::string& detail);

  unsigned long long frames_solved() const { return published_; }
  /// The ownership strength its pose_estimate writer has now.
  int strength() const;

 private:
  void on_landmarks(const msg::Landmarks& sample);
  void on_fused_state(const msg::FusedState& sample);
  void on_control(const msg::Control& sample);
  /// The primary missed its deadline: a backup publishes its newest estimate again (primary_watch.hpp).
  void on_primary_lost();
  /// Sends `estimate` and keeps it for on_primary_lost(). With mutex_ held.
  void publish(const msg::PoseEstimate& estimate);

  /// [s] after a CONTROL_RELOCALIZE or CONTROL_SET_POSE the fused state is no guess for this
  /// long: it still holds the pose the operator does not trust.
  static constexpr double kIgnorePriorAfterRelocalize = 2.0;

  SolverAppConfig config_;
  const FieldMap& map_;
  IlmConfig solver_config_;
  TrackerConfig tracker_config_;
  mutable std::mutex mutex_;              // guards the tracker and the prior (listener threads)
  std::optional<Tracker> tracker_;        ///< re-made by CONTROL_RELOCALIZE
  std::optional<dds::FusedPrior> prior_;  ///< the latest usable fused state of this robot
  double ignore_prior_until_ = 0.0;       ///< [s] frame stamps; see kIgnorePriorAfterRelocalize
  double last_frame_stamp_ = 0.0;         ///< [s] stamp of the last frame taken (for a set pose)
  FrameTimeline timeline_;
  dds::SolverOwnership ownership_;
  std::vector<Observation> observations_;
  dds::LastEstimate last_estimate_;  ///< the newest one sent, for on_primary_lost()
  std::atomic<unsigned long long> received_{0}, published_{0}, dropped_{0};
  dds::Writer<msg::PoseEstimate, msg::PoseEstimatePubSubType> estimates_;
  dds::Writer<msg::Health, msg::HealthPubSubType> health_;
  dds::OwnershipSwitcher switcher_;  // after the writer it changes: stopped before it is deleted
  // Readers last: they are destroyed first, so no callback runs into a half-destroyed app.
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused_;
  dds::Reader<msg::Landmarks, msg::LandmarksPubSubType> landmarks_;
  dds::Reader<msg::Control, msg::ControlPubSubType> control_;
  dds::PrimaryWatch watch_;
};

}  // namespace ilm
