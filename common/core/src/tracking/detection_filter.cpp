#include "ilm/core/tracking/detection_filter.hpp"

#include <cmath>

namespace ilm {
namespace {

bool in_unit_interval(double v) {
  return v >= 0.0 && v <= 1.0;  // false for NaN
}

}  // namespace

std::string DetectionFilterConfig::validate() const {
  if (!T_body_camera.is_finite()) return "camera: pose must be finite";
  if (!in_unit_interval(min_confidence)) return "min_confidence: must be in [0, 1]";
  if (!(min_range >= 0.0) || !std::isfinite(min_range)) return "min_range: must be finite and >= 0";
  if (!(max_range > min_range) || !std::isfinite(max_range))
    return "max_range: must be finite and > min_range";
  if (!(max_abs_coordinate > 0.0) || !std::isfinite(max_abs_coordinate))
    return "max_abs_coordinate: must be finite and > 0";
  if (!(max_age > 0.0) || !std::isfinite(max_age)) return "max_age: must be finite and > 0";
  if (max_detections == 0) return "max_detections: must be > 0";
  return {};
}

const char* to_string(DetectionDrop reason) {
  switch (reason) {
    case DetectionDrop::UnknownType:
      return "unknown_type";
    case DetectionDrop::NonFinite:
      return "non_finite";
    case DetectionDrop::OutOfBounds:
      return "out_of_bounds";
    case DetectionDrop::BadConfidence:
      return "bad_confidence";
    case DetectionDrop::BadCovariance:
      return "bad_covariance";
    case DetectionDrop::LowConfidence:
      return "low_confidence";
    case DetectionDrop::OutOfRange:
      return "out_of_range";
    case DetectionDrop::Overflow:
      return "overflow";
    case DetectionDrop::Count:
      break;
  }
  return "?";
}

unsigned long long DetectionFilterTotals::dropped_detections() const {
  unsigned long long sum = 0;
  for (const auto n : dropped) sum += n;
  return sum;
}

DetectionFilter::DetectionFilter(const DetectionFilterConfig& config) : config_(config) {
  result_.kept.reserve(config_.max_detections);
}

DetectionDrop DetectionFilter::check(const Observation& d, DetectionFrame frame,
                                     Eigen::Vector2d& p_body) const {
  // Malformed input first, so that a NaN never reaches the transform or the comparisons below.
  if (!is_valid(d.type)) return DetectionDrop::UnknownType;
  if (!std::isfinite(d.p_body.x()) || !std::isfinite(d.p_body.y())) return DetectionDrop::NonFinite;
  if (std::abs(d.p_body.x()) > config_.max_abs_coordinate ||
      std::abs(d.p_body.y()) > config_.max_abs_coordinate)
    return DetectionDrop::OutOfBounds;
  if (!in_unit_interval(d.confidence)) return DetectionDrop::BadConfidence;
  // The solver takes a non-finite covariance as invalid input for the whole frame: dropped here.
  if (d.has_covariance() &&
      (!d.covariance.allFinite() || !(d.covariance(0, 0) >= 0.0) || !(d.covariance(1, 1) >= 0.0)))
    return DetectionDrop::BadCovariance;
  if (d.confidence < config_.min_confidence) return DetectionDrop::LowConfidence;
  // p_body = R_body_camera p_camera + t_body_camera
  p_body = frame == DetectionFrame::Camera ? config_.T_body_camera.transform(d.p_body) : d.p_body;
  const double range = p_body.norm();
  if (range < config_.min_range || range > config_.max_range) return DetectionDrop::OutOfRange;
  return DetectionDrop::Count;
}

// Stale frames that advance among themselves by more than max_age are a timeline, not reordered
// samples: the clock stepped back, or the newest stamp was one corrupt frame far ahead (stamped in
// 2038, it made every later frame stale until a restart). The filter follows them from there,
// blind for max_age at most. A NaN stamp never starts or extends a run.
bool DetectionFilter::restarts_timeline(double t) {
  if (!std::isfinite(t)) return false;
  if (!stale_run_ || t < stale_run_last_) {
    stale_run_ = true;
    stale_run_first_ = t;
  }
  stale_run_last_ = t;
  return t - stale_run_first_ > config_.max_age;
}

const DetectionFilterResult& DetectionFilter::filter(double t, const std::vector<Observation>& detections,
                                                     DetectionFrame frame) {
  result_.kept.clear();
  result_.dropped.fill(0);
  // A frame older than the newest one would make the solvers step back in time: dropped whole.
  // A NaN stamp compares false everywhere and is treated as stale.
  if (!(t >= newest_t_)) {
    const bool stale = !(t >= newest_t_ - config_.max_age);
    if (stale && restarts_timeline(t)) {
      ++totals_.timeline_restarts;
    } else {
      result_.status = stale ? FrameStatus::Stale : FrameStatus::Backwards;
      ++(stale ? totals_.frames_stale : totals_.frames_backwards);
      return result_;
    }
  }
  stale_run_ = false;
  newest_t_ = t;
  result_.status = FrameStatus::Accepted;
  ++totals_.frames_accepted;
  for (const Observation& d : detections) {
    Eigen::Vector2d p_body;
    DetectionDrop reason = check(d, frame, p_body);
    if (reason == DetectionDrop::Count && result_.kept.size() >= config_.max_detections)
      reason = DetectionDrop::Overflow;  // keeps the no-allocation guarantee for oversized input
    if (reason != DetectionDrop::Count) {
      ++result_.dropped[static_cast<std::size_t>(reason)];
      continue;
    }
    Observation kept{d.type, p_body, d.confidence, d.covariance};
    // A camera-frame covariance turns with the camera: C_body = R C_camera R^T.
    if (frame == DetectionFrame::Camera && d.has_covariance()) {
      const Eigen::Matrix2d r = config_.T_body_camera.rotation();
      kept.covariance = r * d.covariance * r.transpose();
    }
    result_.kept.push_back(kept);
  }
  for (std::size_t i = 0; i < kDetectionDropCount; ++i) totals_.dropped[i] += result_.dropped[i];
  return result_;
}

}  // namespace ilm
