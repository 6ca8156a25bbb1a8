#pragma once
// The paper's localization framework in one object (paper, "Localization Framework" and
// "Filtering"): the Tracker (global localization, ILM from the guess, outlier dropping, lost state)
// plus an EKF on odometry. The EKF predicts between frames, corrects on every accepted ILM pose,
// and its pose is the next frame's guess. ilm-localize runs this on logs; the services split the
// same two halves into the solver and fusion processes.

#include <optional>
#include <vector>

#include "ilm/core/pose_ekf.hpp"
#include "ilm/core/tracker.hpp"

namespace ilm {

enum class FusionMode {
  Off,   ///< ILM frame by frame; odometry is ignored
  On,    ///< always filter (without odometry the EKF holds the pose between frames)
  Auto,  ///< filter once the first odometry sample arrives
};

class FusedLocalizer {
 public:
  FusedLocalizer(const FieldMap& map, const IlmConfig& solver_config, const TrackerConfig& tracker_config,
                 FusionMode mode, const EkfConfig& ekf_config = {});

  /// Skips global localization: the robot is known to be at `pose` at time t.
  void set_pose(const Pose2& pose, const Eigen::Matrix3d& covariance, double t);
  /// Odometry measured at time t; it holds until the next sample (zero-order hold).
  void add_odometry(double t, const Odometry& odometry);
  /// Localizes the frame observed at time t (frames and odometry in time order).
  const TrackUpdate& add_frame(double t, const std::vector<Observation>& observations);

  bool fusing() const { return fusing_; }
  /// The filtered pose (nullopt while not fusing or before the first fix).
  std::optional<Pose2> fused_pose() const;
  const Tracker& tracker() const { return tracker_; }

 private:
  void predict_to(double t);

  Tracker tracker_;
  PoseEkf ekf_;
  FusionMode mode_;
  bool fusing_ = false;
  bool have_odometry_ = false;
  Odometry odometry_;
  double time_ = 0.0;  ///< [s] time the EKF state refers to
};

}  // namespace ilm
