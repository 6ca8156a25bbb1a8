#pragma once
// The perception adapter's filtering (ilm-perception: detections -> landmarks, docs/services.md):
// camera-to-body transform, sanity checks on every detection, confidence and range filters, and
// rejection of whole frames that arrive out of order or too late. A pure function of its config and
// the newest frame time seen; no allocation per frame after construction (the output buffer is sized
// for the IDL bound of 256 detections).

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "ilm/core/model/landmark.hpp"
#include "ilm/core/model/pose2.hpp"

namespace ilm {

struct DetectionFilterConfig {
  Pose2 T_body_camera;               ///< camera pose in the body frame ([m], [m], [rad]); identity default
  double min_confidence = 0.0;       ///< detections below this are dropped, in [0, 1]
  double min_range = 0.0;            ///< [m] body-frame distance below which a detection is dropped
  double max_range = 12.0;           ///< [m] body-frame distance above which a detection is dropped
  double max_abs_coordinate = 20.0;  ///< [m] |x| or |y| of the input above this is absurd
  double max_age = 1.0;              ///< [s] a frame older than the newest one by more is stale
  std::size_t max_detections = 256;  ///< per frame (the IDL bound); more are dropped as overflow

  /// Empty when usable, otherwise the first bad member and why ("max_range: must be > min_range").
  std::string validate() const;
};

/// Which frame the input detections are given in.
enum class DetectionFrame { Camera, Body };

/// Why one detection was dropped. The first five are malformed input, the rest are filters.
enum class DetectionDrop : std::size_t {
  UnknownType = 0,  ///< an enumerator no LandmarkType has
  NonFinite,        ///< x or y NaN or infinite
  OutOfBounds,      ///< |x| or |y| above max_abs_coordinate
  BadConfidence,    ///< confidence NaN or outside [0, 1]
  BadCovariance,    ///< a covariance given (not all zero) that is not finite or has a negative variance
  LowConfidence,    ///< below min_confidence
  OutOfRange,       ///< body-frame distance outside [min_range, max_range]
  Overflow,         ///< beyond max_detections in one frame
  Count
};
inline constexpr std::size_t kDetectionDropCount = static_cast<std::size_t>(DetectionDrop::Count);
/// "unknown_type", "non_finite", ...: the spelling used in health details.
const char* to_string(DetectionDrop reason);

enum class FrameStatus {
  Accepted,
  Backwards,  ///< older than the newest frame seen (reordered), but within max_age of it
  Stale,      ///< older than the newest frame seen by more than max_age
};

using DetectionDropCounts = std::array<unsigned long long, kDetectionDropCount>;

struct DetectionFilterResult {
  FrameStatus status = FrameStatus::Accepted;
  /// Body frame, each with its covariance (turned into the body frame for camera-frame input);
  /// empty unless Accepted.
  std::vector<Observation> kept;
  DetectionDropCounts dropped{};  ///< this frame's dropped detections (all zero unless Accepted)
};

/// Counters since construction.
struct DetectionFilterTotals {
  unsigned long long frames_accepted = 0, frames_backwards = 0, frames_stale = 0;
  unsigned long long timeline_restarts = 0;  ///< stale frames taken as a new timeline (detection_filter.cpp)
  DetectionDropCounts dropped{};
  unsigned long long dropped_detections() const;
  unsigned long long dropped_frames() const { return frames_backwards + frames_stale; }
};

class DetectionFilter {
 public:
  /// `config` must be valid (config.validate() empty); the caller checks while configuring.
  explicit DetectionFilter(const DetectionFilterConfig& config);

  /// Filters the frame observed at `t` [s]. Observations may carry an invalid type (see is_valid).
  /// The reference stays valid until the next call.
  const DetectionFilterResult& filter(double t, const std::vector<Observation>& detections,
                                      DetectionFrame frame);

  const DetectionFilterTotals& totals() const { return totals_; }
  const DetectionFilterConfig& config() const { return config_; }

 private:
  /// The reason `d` is dropped, or DetectionDrop::Count when it is kept; p_body is set when kept.
  DetectionDrop check(const Observation& d, DetectionFrame frame, Eigen::Vector2d& p_body) const;

  DetectionFilterConfig config_;
  double newest_t_ = -std::numeric_limits<double>::infinity();
  bool restarts_timeline(double t);
  // A run of consecutive stale frames (restarts_timeline()).
  bool stale_run_ = false;
  double stale_run_first_ = 0.0, stale_run_last_ = 0.0;
  DetectionFilterResult result_;
  DetectionFilterTotals totals_;
};

}  // namespace ilm
