#pragma once
// The paper's framework (paper, "Localization Framework" and "Filtering") with the fusion filter
// chosen by configuration: the core's Tracker plus a PoseFusion (EkfFusion, the EKF, or
// ParticleFusion), in the order FusedLocalizer uses: the fused pose is each frame's guess, an
// accepted frame is fused, a relocalized one restarts the filter at the frame's stamp. This is what
// the fusion service does with the same filters, so `ilm-localize --fusion ekf|particle` compares them.
// Header-only: ilm-localize's sources are listed in tools/CMakeLists.txt.

#include <memory>
#include <optional>
#include <vector>

#include "ilm/core/fused_localizer.hpp"
#include "ilm/core/pose_fusion_factory.hpp"
#include "ilm/core/tracker.hpp"

namespace ilm {

class FilterLocalizer {
 public:
  FilterLocalizer(const FieldMap& map, const IlmConfig& solver_config, const TrackerConfig& tracker_config,
                  FusionMode mode, const PoseFusionConfig& fusion_config);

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
  Tracker tracker_;
  std::unique_ptr<PoseFusion> fusion_;
  FusionMode mode_;
  bool fusing_ = false;
};

inline FilterLocalizer::FilterLocalizer(const FieldMap& map, const IlmConfig& solver_config,
                                        const TrackerConfig& tracker_config, FusionMode mode,
                                        const PoseFusionConfig& fusion_config)
    : tracker_(map, solver_config, tracker_config),
      fusion_(make_pose_fusion(fusion_config)),
      mode_(mode),
      fusing_(mode == FusionMode::On) {}

inline void FilterLocalizer::set_pose(const Pose2& pose, const Eigen::Matrix3d& covariance, double t) {
  tracker_.set_pose(pose, t);
  fusion_->reset(pose, covariance, t);
}

inline void FilterLocalizer::add_odometry(double t, const Odometry& odometry) {
  if (mode_ == FusionMode::Off || !odometry.is_finite()) return;
  if (mode_ == FusionMode::Auto) fusing_ = true;
  fusion_->add_odometry(t, odometry);
}

inline const TrackUpdate& FilterLocalizer::add_frame(double t, const std::vector<Observation>& observations) {
  // The fused pose refers to the newest odometry, at or just before the frame (the log writes the
  // odometry of a stamp before its frame).
  const bool use_prior = fusing_ && fusion_->initialized();
  const Pose2 prior = fusion_->pose();
  const Eigen::Matrix3d prior_covariance = fusion_->covariance();
  const TrackUpdate& u =
      tracker_.update(t, observations, use_prior ? &prior : nullptr, use_prior ? &prior_covariance : nullptr);
  if (fusing_ && u.accepted) {
    // A relocalized pose starts the filter afresh at the frame's stamp, keeping the odometry.
    if (u.relocalized && fusion_->initialized())
      fusion_->restore(t, u.result.pose, u.result.covariance);
    else
      fusion_->add_estimate(t, u.result.pose, u.result.covariance);
  }
  return u;
}

inline std::optional<Pose2> FilterLocalizer::fused_pose() const {
  if (!fusing_ || !fusion_->initialized()) return std::nullopt;
  return fusion_->pose();
}

}  // namespace ilm
