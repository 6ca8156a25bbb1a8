#pragma once
// ilm-amcl's DDS side: the core's augmented MCL (Probabilistic Robotics Table 8.3, the paper's
// aMCL baseline) behind the same topics as ilm-solver, so that the rest of the system cannot tell
// which solver runs: `landmarks` and `odometry` in (the particles' motion update needs odometry),
// the latest `fused_state` to start from, `pose_estimate` out for every frame (with its status),
// `health` on request, `control` like ilm-solver (swap, set pose, relocalize).
//
// Odometry arrives ahead of the frames (a frame is stamped with its exposure time and reaches the
// solver tens of milliseconds later), so it is queued and integrated up to each frame's stamp
// before the frame is weighed: the particles are where the robot was when the camera saw it.

#include <atomic>
#include <chrono>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ilm/core/amcl.hpp"
#include "ilm/core/frame_timeline.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/fused_prior.hpp"
#include "ilm/dds/ownership.hpp"
#include "ilm/dds/primary_watch.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm {

struct AmclAppConfig {
  std::string robot_id = "robot1";
  std::string solver_name = "amcl";  ///< the `solver` field of pose_estimate
  std::string process_name = "ilm-amcl";
  int strength = 10;  ///< rank of its pose_estimate writer among the solvers (dds/ownership.hpp)
};

class AmclApp {
 public:
  AmclApp(dds::Participant& participant, const FieldMap& map, const AmclConfig& amcl_config,
          const AmclAppConfig& config);

  /// Publishes this process's `health` sample (counters since start).
  void publish_health(msg::HealthState state, const std::string& detail);

  unsigned long long frames_solved() const { return published_; }
  /// The ownership strength its pose_estimate writer has now.
  int strength() const;

 private:
  void on_landmarks(const msg::Landmarks& sample);
  void on_odometry(const msg::Odometry& sample);
  void on_fused_state(const msg::FusedState& sample);
  void on_control(const msg::Control& sample);
  /// The primary missed its deadline: a backup publishes its newest estimate again (primary_watch.hpp).
  void on_primary_lost();
  /// Sends `estimate` and keeps it for on_primary_lost(). With mutex_ held.
  void publish(const msg::PoseEstimate& estimate);
  /// Integrates the queued odometry stamped up to t [s]. With mutex_ held.
  void integrate_odometry_until(double t);
  /// Restarts the cloud around a current, sharp fused state when the filter has not converged.
  void maybe_start_from_prior(double t);  // with mutex_ held

  /// [s] odometry this much older than the newest sample is integrated without waiting for a
  /// frame (frames stopped: the cloud keeps moving with the robot).
  static constexpr double kMaxOdometryWait = 0.5;
  /// Frames in a row without an ok estimate after which a fused state may restart the cloud. A
  /// backup started mid-run (or restarted) thus starts where fusion knows the robot is, instead of
  /// converging from the rules' start distribution on the touch lines.
  static constexpr int kRestartAfterFrames = 10;
  /// The fused state's use as a start follows ilm-solver's rules for its guess (fused_prior.hpp).
  /// [s] after a CONTROL_RELOCALIZE or CONTROL_SET_POSE the fused state starts nothing for this long.
  static constexpr double kIgnorePriorAfterCommand = 2.0;
  /// Floors of the estimate's covariance ([m], [rad] sigma): the cloud's spread after resampling
  /// can be a few centimetres, which fusion would take as near-certain.
  static constexpr double kMinSigma = 0.1, kMinHeadingSigma = 0.05;
  /// Odometry faster than this is malformed ([m/s], [rad/s]; as ilm-fusion's checks).
  static constexpr double kMaxSpeed = 10.0, kMaxYawRate = 20.0;

  AmclAppConfig config_;
  mutable std::mutex mutex_;  // guards everything below up to the counters (listener threads)
  Amcl amcl_;
  std::deque<std::pair<double, Odometry>> odometry_;  ///< (stamp [s], velocities), not integrated yet
  double last_odometry_time_ = -1.0;                  ///< [s]
  std::optional<dds::FusedPrior> prior_;              ///< the latest usable fused state
  double ignore_prior_until_ = 0.0;                   ///< [s] frame stamps
  double last_frame_stamp_ = 0.0;                     ///< [s]
  int not_ok_in_a_row_ = kRestartAfterFrames;         ///< frames without an ok estimate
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
  dds::Reader<msg::Odometry, msg::OdometryPubSubType> odometry_reader_;
  dds::Reader<msg::Landmarks, msg::LandmarksPubSubType> landmarks_;
  dds::Reader<msg::Control, msg::ControlPubSubType> control_;
  dds::PrimaryWatch watch_;
};

}  // namespace ilm
