#pragma once
// The paper's localization framework in one object (paper, "Localization Framework" and
// "Filtering"): the Tracker (global localization, ILM from the guess, outlier dropping, lost state)
// plus a PoseFusion filter on odometry. The filter's pose is each frame's guess, an accepted frame
// is fused, and a relocalized one restarts the filter at the frame's stamp. The filter is
// InOrderEkfFusion unless another is given: EkfFusion or ParticleFusion, the filters the fusion
// service runs (make_pose_fusion), so that ilm-localize can compare them on a log. The services
// split the same two halves into the solver and fusion processes.

#include <memory>
#include <optional>
#include <vector>

#include "ilm/core/fusion/in_order_ekf_fusion.hpp"
#include "ilm/core/fusion/pose_fusion.hpp"
#include "ilm/core/tracking/tracker.hpp"

namespace ilm {

enum class FusionMode {
  Off,   ///< ILM frame by frame; odometry is ignored
  On,    ///< always filter (without odometry the filter holds the pose between frames)
  Auto,  ///< filter once the first odometry sample arrives
};

class FusedLocalizer {
 public:
  FusedLocalizer(const FieldMap& map, const IlmConfig& solver_config, const TrackerConfig& tracker_config,
                 FusionMode mode, std::unique_ptr<PoseFusion> fusion = std::make_unique<InOrderEkfFusion>());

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
  const PoseFusion& fusion() const { return *fusion_; }

 private:
  Tracker tracker_;
  std::unique_ptr<PoseFusion> fusion_;
  FusionMode mode_;
  bool fusing_ = false;
};

}  // namespace ilm
