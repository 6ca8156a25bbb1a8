#pragma once
// Statistics of a live run as the monitor sees it (docs/services.md, "ilm-monitor"): fused states
// against ground truth at the same stamp, frame-to-fused latency, the longest gap between fused
// states and the solver's time per frame. Pure C++ (Eigen via Pose2) so that it is unit-tested
// without DDS; the caller serializes access (one mutex in the monitor).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "ilm/core/evaluation/accuracy.hpp"
#include "ilm/core/model/pose2.hpp"

namespace ilm {

/// Linear-interpolated percentile (q in [0, 1]) of `values`; 0 for an empty set.
inline double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (rank - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

struct PercentileSummary {
  double p50 = 0.0, p99 = 0.0, max = 0.0;
  std::size_t count = 0;
};

inline PercentileSummary summarize(const std::vector<double>& values) {
  PercentileSummary s;
  s.count = values.size();
  if (values.empty()) return s;
  s.p50 = percentile(values, 0.5);
  s.p99 = percentile(values, 0.99);
  s.max = *std::max_element(values.begin(), values.end());
  return s;
}

inline bool is_finite(const Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

class RunStatistics {
 public:
  /// Stamps are matched on whole milliseconds: every process stamps on the simulator's 10 ms grid,
  /// and rounding absorbs the float noise of sec/nanosec round trips.
  static std::int64_t to_ms(double t) { return std::llround(t * 1000.0); }

  /// A ground-truth pose; false (and counted) when it is not finite.
  bool add_truth(double t, const Pose2& pose) {
    if (!std::isfinite(t) || !is_finite(pose)) return reject();
    truth_[to_ms(t)] = pose;
    return true;
  }

  /// A fused state that arrived at `arrival` (system clock [s]). Every state counts for the gap;
  /// only localized ones are compared with ground truth and only finite ones are kept.
  /// `written`: when fusion wrote it (the sample's source timestamp; NaN when unknown), which ends
  /// the frame's latency to the fused state's publication, without the hop to this reader.
  bool add_fused(double t, const Pose2& pose, bool localized, unsigned long long last_frame_id,
                 double arrival, double written = std::numeric_limits<double>::quiet_NaN()) {
    if (last_arrival_) max_gap_ = std::max(max_gap_, arrival - *last_arrival_);
    last_arrival_ = arrival;
    if (!std::isfinite(t) || !is_finite(pose)) return reject();
    if (localized) fused_[to_ms(t)] = pose;
    // The first fused state whose last_frame_id is a frame's id ends that frame's latency; frames
    // it passed over were never fused (the solver could not localize them, or fusion gated them):
    // they have no latency and are counted apart.
    if (!max_frame_id_ || last_frame_id > *max_frame_id_) {
      max_frame_id_ = last_frame_id;
      remember(recent_fused_ids_, last_frame_id, written);
    }
    while (!pending_frames_.empty() && pending_frames_.front().first <= last_frame_id) {
      if (pending_frames_.front().first == last_frame_id) {
        latencies_.push_back(arrival - pending_frames_.front().second);
        add_published(last_frame_id, pending_frames_.front().second, written);
      } else
        ++unfused_frames_;
      pending_frames_.pop_front();
    }
    return true;
  }

  /// A landmarks frame observed at `stamp` that arrived at `arrival` (system clock [s]).
  void add_frame(unsigned long long frame_id, double stamp, double arrival) {
    if (!std::isfinite(stamp)) {
      reject();
      return;
    }
    landmarks_latencies_.push_back(arrival - stamp);
    // A fused state already covering this frame can arrive before the frame itself (two topics,
    // two delivery paths): then the frame ends at its own arrival.
    if (max_frame_id_ && frame_id <= *max_frame_id_) {
      if (const std::optional<double> fused_written = recalled(recent_fused_ids_, frame_id)) {
        latencies_.push_back(arrival - stamp);
        add_published(frame_id, stamp, *fused_written);
      } else
        ++unfused_frames_;
      return;
    }
    // Frame ids only grow; a smaller one is a restarted producer: the old ones will never end.
    if (!pending_frames_.empty() && frame_id < pending_frames_.back().first) pending_frames_.clear();
    pending_frames_.emplace_back(frame_id, stamp);
    // Frames the solver never localizes would otherwise pile up forever.
    if (pending_frames_.size() > kMaxPendingFrames) {
      pending_frames_.pop_front();
      ++unfused_frames_;
    }
  }

  /// A pose estimate of a frame observed at `stamp` arrived at `arrival` (system clock [s]): the
  /// middle point of the latency breakdown (landmarks, pose_estimate, fused_state).
  void add_estimate_arrival(double stamp, double arrival) {
    if (std::isfinite(stamp))
      estimate_latencies_.push_back(arrival - stamp);
    else
      reject();
  }

  /// A `detections` sample (the camera's frame, before perception) arrived at `arrival`.
  void add_detections_arrival(double stamp, double arrival) {
    if (std::isfinite(stamp))
      detections_latencies_.push_back(arrival - stamp);
    else
      reject();
  }

  /// A frame's sample of a stage before fusion, written at `written` by its writer's clock (the
  /// sample's source timestamp): the breakdown without the hops to the monitor.
  enum class Stage { kDetections, kLandmarks, kEstimate };
  void add_write(Stage stage, double stamp, double written) {
    if (std::isfinite(stamp) && std::isfinite(written))
      write_latencies_[static_cast<std::size_t>(stage)].push_back(written - stamp);
  }
  /// The camera's sample of frame `frame_id` written at `written`: a fused state that includes the
  /// frame ends its pipeline latency (pipeline_latency_s()).
  void add_frame_input_write(unsigned long long frame_id, double written) {
    if (std::isfinite(written)) remember(input_writes_, frame_id, written);
  }
  /// From the write of a frame's camera sample (detections or camera_detections) to the write of
  /// the first fused state that includes it: the localization's own latency, without the camera's
  /// time from exposure to its sample and without the hop to the monitor.
  PercentileSummary pipeline_latency_s() const { return summarize(pipeline_latencies_); }
  /// Observation stamp to the write of that stage's sample.
  PercentileSummary write_latency_s(Stage stage) const {
    return summarize(write_latencies_[static_cast<std::size_t>(stage)]);
  }

  void add_solve_time(double us) {
    if (std::isfinite(us) && us >= 0.0)
      solve_times_.push_back(us);
    else
      reject();
  }

  /// Latest ground truth at or before `t` (to the millisecond).
  std::optional<Pose2> truth_at_or_before(double t) const {
    auto it = truth_.upper_bound(to_ms(t));
    if (it == truth_.begin()) return std::nullopt;
    return std::prev(it)->second;
  }

  /// Fused (localized) states with a ground truth at the same stamp.
  AccuracyStats accuracy() const {
    AccuracyStats stats;
    for (const auto& [ms, pose] : fused_)
      if (auto it = truth_.find(ms); it != truth_.end()) stats.add(pose, it->second);
    return stats;
  }

  PercentileSummary latency_s() const { return summarize(latencies_); }
  /// A frame's observation stamp to the write of the first fused state that includes it.
  PercentileSummary published_latency_s() const { return summarize(published_latencies_); }
  /// Observation stamp to the camera's `detections` sample at the monitor.
  PercentileSummary detections_latency_s() const { return summarize(detections_latencies_); }
  /// Observation stamp to the frame's `landmarks` sample at the monitor.
  PercentileSummary landmarks_latency_s() const { return summarize(landmarks_latencies_); }
  /// Observation stamp to the frame's `pose_estimate` at the monitor.
  PercentileSummary estimate_latency_s() const { return summarize(estimate_latencies_); }
  PercentileSummary solve_time_us() const { return summarize(solve_times_); }
  double max_fused_gap_s() const { return max_gap_; }
  /// Frames no fused state ever included (not localized, gated, or overtaken by a newer frame).
  unsigned long long unfused_frames() const { return unfused_frames_; }
  unsigned long long rejected() const { return rejected_; }

  const std::map<std::int64_t, Pose2>& truth() const { return truth_; }
  const std::map<std::int64_t, Pose2>& fused() const { return fused_; }

  static constexpr std::size_t kMaxPendingFrames = 1000;
  /// Fused frame ids remembered for frames that arrive after the fused state including them.
  static constexpr std::size_t kRecentFusedIds = 256;

 private:
  /// Frame `frame_id`, observed at `stamp`, is in a fused state written at `written` (NaN: unknown).
  void add_published(unsigned long long frame_id, double stamp, double written) {
    if (!std::isfinite(written)) return;
    published_latencies_.push_back(written - stamp);
    if (const std::optional<double> input = recalled(input_writes_, frame_id))
      pipeline_latencies_.push_back(written - *input);
  }

  /// The newest kRecentFusedIds (frame id, write time) pairs, and the time of frame `frame_id`.
  using RecentWrites = std::deque<std::pair<unsigned long long, double>>;
  static void remember(RecentWrites& recent, unsigned long long frame_id, double written) {
    recent.emplace_back(frame_id, written);
    if (recent.size() > kRecentFusedIds) recent.pop_front();
  }
  static std::optional<double> recalled(const RecentWrites& recent, unsigned long long frame_id) {
    const auto it =
        std::find_if(recent.begin(), recent.end(), [&](const auto& e) { return e.first == frame_id; });
    if (it == recent.end()) return std::nullopt;
    return it->second;
  }

  bool reject() {
    ++rejected_;
    return false;
  }

  std::map<std::int64_t, Pose2> truth_, fused_;                       // by stamp [ms]
  std::deque<std::pair<unsigned long long, double>> pending_frames_;  // (frame id, stamp)
  std::optional<unsigned long long> max_frame_id_;
  RecentWrites recent_fused_ids_;  // ascending, each fused frame id with its state's write time
  std::optional<double> last_arrival_;
  double max_gap_ = 0.0;
  std::vector<double> latencies_, published_latencies_, detections_latencies_, landmarks_latencies_,
      estimate_latencies_, solve_times_;
  std::vector<double> write_latencies_[3];  // by Stage
  std::vector<double> pipeline_latencies_;
  RecentWrites input_writes_;  // each frame's camera sample's write time
  unsigned long long rejected_ = 0, unfused_frames_ = 0;
};

}  // namespace ilm
