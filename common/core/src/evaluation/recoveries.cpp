#include "ilm/core/evaluation/recoveries.hpp"

#include <algorithm>
#include <cmath>

namespace ilm {
namespace {

/// [m] a jump must exceed the walk by this much: one sample's worth of noise in the stamps.
constexpr double kJumpMargin = 0.2;
constexpr double kTurnMargin = 0.3;  ///< [rad]
/// A fused pose within this many times the tolerance of the truth's mirror has taken the mirror.
constexpr double kMirrorFactor = 3.0;

/// Position and heading together, 1 m per radian (as the tracker weighs its candidates).
double pose_distance(const Pose2& a, const Pose2& b) {
  return position_distance(a, b) + heading_distance(a, b);
}

}  // namespace

const char* to_string(RecoveryEventKind kind) {
  switch (kind) {
    case RecoveryEventKind::Unpenalized:
      return "unpenalized";
    case RecoveryEventKind::Kidnapped:
      return "kidnapped";
    case RecoveryEventKind::Placed:
      return "placed";
  }
  return "?";
}

std::vector<double> find_truth_jumps(const std::map<std::int64_t, Pose2>& truth, double max_speed,
                                     double max_turn_rate) {
  std::vector<double> jumps;
  for (auto it = truth.begin(); it != truth.end() && std::next(it) != truth.end(); ++it) {
    const auto next = std::next(it);
    const double dt = static_cast<double>(next->first - it->first) * 1e-3;
    if (position_distance(it->second, next->second) > max_speed * dt + kJumpMargin ||
        heading_distance(it->second, next->second) > max_turn_rate * dt + kTurnMargin)
      jumps.push_back(static_cast<double>(next->first) * 1e-3);
  }
  return jumps;
}

std::vector<Recovery> measure_recoveries(const std::map<std::int64_t, Pose2>& truth,
                                         const std::map<std::int64_t, Pose2>& fused,
                                         const std::vector<RecoveryEvent>& events,
                                         const std::vector<double>& interruptions,
                                         const RecoveryTolerance& tolerance) {
  std::vector<Recovery> out;
  const double data_end = fused.empty() ? 0.0 : static_cast<double>(std::prev(fused.end())->first) * 1e-3;
  for (std::size_t k = 0; k < events.size(); ++k) {
    Recovery r;
    r.event = events[k];
    r.window_end = k + 1 < events.size() ? events[k + 1].time : std::max(data_end, r.event.time) + 1e-3;
    for (const double t : interruptions)
      if (t > r.event.time) r.window_end = std::min(r.window_end, t);
    // Recovery is the first fused state within tolerance after the last stretch outside it that
    // lasted longer than max_excursion.
    std::optional<double> first_good, out_since;
    const auto begin = fused.lower_bound(std::llround(r.event.time * 1000.0));
    const auto end = fused.lower_bound(std::llround(r.window_end * 1000.0));
    for (auto it = begin; it != end; ++it) {
      const auto t = truth.find(it->first);
      if (t == truth.end()) continue;
      ++r.fused_states;
      const Pose2& pose = it->second;
      const double stamp = static_cast<double>(it->first) * 1e-3;
      const bool within = position_distance(pose, t->second) <= tolerance.position &&
                          heading_distance(pose, t->second) <= tolerance.heading;
      if (within) {
        if (!first_good) first_good = stamp;
        out_since.reset();
        continue;
      }
      if (!out_since) out_since = stamp;
      if (stamp - *out_since >= tolerance.max_excursion || !first_good) first_good.reset();
      // At the mirror, not merely nearer it: the pose held from before the event is neither.
      const Pose2 mirror = mirrored_through_centre(t->second);
      if (position_distance(pose, mirror) <= kMirrorFactor * tolerance.position &&
          heading_distance(pose, mirror) <= kMirrorFactor * tolerance.heading &&
          pose_distance(pose, mirror) < pose_distance(pose, t->second))
        r.mirror_taken = true;
    }
    // Outside at the window's end for longer than an excursion: not back.
    if (out_since && r.window_end - *out_since >= tolerance.max_excursion) first_good.reset();
    if (first_good) r.recovered_after = std::max(0.0, *first_good - r.event.time);
    out.push_back(r);
  }
  return out;
}

}  // namespace ilm
