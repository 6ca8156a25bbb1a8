#pragma once
// The fused pose's error against the ground truth over the run, in bins of 100 ms of arrival time
// at the monitor (system clock): what a fault run (tools/fault_matrix.sh, docs/robustness.md) is
// analysed from afterwards. Arrival, not stamp, so that the bins line up with the wall-clock times
// at which faults were injected even when a fault shifts the stamps. About 40 bytes per bin: 2.4 MB
// for an hour.

#include <cmath>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <vector>

#include "ilm/core/model/pose2.hpp"

namespace ilm {

class ErrorSeries {
 public:
  static constexpr double kPeriod = 0.1;  ///< [s]

  /// A localized fused state that arrived at `arrival` [s, system clock], and the truth at its stamp.
  void add(double arrival, const Pose2& fused, const Pose2& truth) {
    if (!std::isfinite(arrival)) return;
    if (bins_.empty()) start_ = std::floor(arrival / kPeriod) * kPeriod;
    const double offset = (arrival - start_) / kPeriod;
    if (offset < 0.0 || offset > 1e7) return;  // the system clock stepped: not placeable
    const auto k = static_cast<std::size_t>(offset);
    if (k >= bins_.size()) bins_.resize(k + 1);
    Bin& b = bins_[k];
    const double position = std::hypot(fused.x - truth.x, fused.y - truth.y);
    const double heading = std::abs(wrap_angle(fused.theta - truth.theta)) * 180.0 / M_PI;
    b.max_position = std::max(b.max_position, position);
    b.sum_position += position;
    b.max_heading = std::max(b.max_heading, heading);
    ++b.count;
  }

  /// Columns: bin k covers [start_s + k * period_s, start_s + (k + 1) * period_s); a bin without a
  /// matched fused state has count 0 and nulls.
  nlohmann::json to_json() const {
    using nlohmann::json;
    json max_position = json::array(), mean_position = json::array(), max_heading = json::array(),
         count = json::array();
    for (const Bin& b : bins_) {
      const bool any = b.count > 0;
      max_position.push_back(any ? json(b.max_position) : json(nullptr));
      mean_position.push_back(any ? json(b.sum_position / b.count) : json(nullptr));
      max_heading.push_back(any ? json(b.max_heading) : json(nullptr));
      count.push_back(b.count);
    }
    return {{"period_s", kPeriod},
            {"start_s", bins_.empty() ? json(nullptr) : json(start_)},
            {"max_position_error_m", max_position},
            {"mean_position_error_m", mean_position},
            {"max_heading_error_deg", max_heading},
            {"fused_states", count}};
  }

 private:
  struct Bin {
    double max_position = 0.0, sum_position = 0.0, max_heading = 0.0;
    unsigned count = 0;
  };
  double start_ = 0.0;  ///< [s] system clock, a multiple of kPeriod
  std::vector<Bin> bins_;
};

}  // namespace ilm
