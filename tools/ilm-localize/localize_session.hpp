#pragma once
// The loop of ilm-localize: reads log records, feeds them to a FusedLocalizer (the paper's
// framework, in the core: with its in-order EKF, or with the service's PoseFusion filter that
// --fusion ekf|particle names) or to the aMCL baseline (--solver amcl) and writes one JSON line per
// frame.

#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ilm/camera/camera_frame.hpp"
#include "ilm/core/amcl/amcl.hpp"
#include "ilm/core/evaluation/accuracy.hpp"
#include "ilm/core/fused_localizer.hpp"
#include "ilm/core/fusion/pose_fusion_factory.hpp"
#include "ilm/recording/jsonl_log.hpp"

namespace ilm {

struct SessionSummary {
  long frames = 0;
  long malformed_lines = 0;
  long odometry_samples = 0;
  std::map<std::string, long> statuses;  ///< frames per output status
  AccuracyStats ilm;                     ///< accepted ILM poses against ground truth
  AccuracyStats fused;                   ///< fused poses against ground truth (fusion on)
  bool fusion = false;
  std::string fusion_filter = "EKF";    ///< the filter's name in the summary
  double mean_solve_us = 0.0;           ///< mean time per frame in the tracker [us]
  bool amcl = false;                    ///< the aMCL baseline ran instead of ILM
  AccuracyStats amcl_pose;              ///< aMCL estimates against ground truth, from its first ok frame on
  double mean_motion_us = 0.0;          ///< aMCL: mean time per odometry sample (motion update) [us]
  long camera_frames = 0;               ///< frames given as pixels, projected with the camera model
  camera::ProjectionCounts projection;  ///< their pixels: projected, refused by reason
  double mean_projection_us = 0.0;      ///< mean time to project a camera frame [us]
};

/// How camera frames (pixels) of a log are projected: the robot file's settings, or the defaults.
struct CameraInput {
  camera::ProjectionConfig projection;
  std::optional<camera::RobotDescription> robot;  ///< for head + torso angles, intrinsics left out
};

/// The log to localize: a JSON-lines stream, or records already decoded (an MCAP recording).
struct LogInput {
  std::istream* in = nullptr;
  const std::vector<recording::Record>* records = nullptr;  ///< used when set
  std::string source;                                       ///< the file's name, for the warnings
};

class LocalizeSession {
 public:
  /// With `filter`, the frames are fused by that PoseFusion filter (make_pose_fusion); without it
  /// by InOrderEkfFusion with `ekf_config`.
  LocalizeSession(const FieldMap& map, const IlmConfig& config, const TrackerConfig& tracker_config,
                  const EkfConfig& ekf_config, std::optional<Pose2> initial, FusionMode fusion,
                  const std::optional<PoseFusionConfig>& filter = std::nullopt,
                  const CameraInput& camera = {});

  /// Reads the whole log; writes one JSON line per frame to `out`; reports malformed lines on the
  /// log with their line number. Camera frames are projected into landmarks first; one that
  /// cannot be (no pose, bad intrinsics) is malformed too.
  SessionSummary run(const LogInput& input, std::ostream& out);

 private:
  FusedLocalizer localizer_;
  camera::FrameProjector projector_;
  std::string filter_name_ = "EKF";
};

/// The same loop with the augmented MCL baseline (paper, "Field Test"): odometry drives the motion
/// update, every frame the measurement update; the estimate is the heaviest cluster's mean.
class AmclSession {
 public:
  AmclSession(const FieldMap& map, const AmclConfig& config, std::optional<Pose2> initial,
              const CameraInput& camera = {});
  SessionSummary run(const LogInput& input, std::ostream& out);

 private:
  Amcl amcl_;
  camera::FrameProjector projector_;
};

void print_summary(const SessionSummary& summary, std::ostream& out);

}  // namespace ilm
