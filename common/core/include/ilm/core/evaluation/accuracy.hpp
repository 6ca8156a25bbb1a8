#pragma once
// Error statistics of estimated against true poses: RMSE, minimum and maximum of the position and
// heading errors, as the paper's Table (paper, "Field Test") reports them.

#include <algorithm>
#include <cmath>
#include <limits>

#include "ilm/core/model/pose2.hpp"

namespace ilm {

class AccuracyStats {
 public:
  void add(const Pose2& estimate, const Pose2& truth) {
    const double e_pos = position_distance(estimate, truth), e_head = heading_distance(estimate, truth);
    ++count_;
    sum_sq_position_ += e_pos * e_pos;
    sum_sq_heading_ += e_head * e_head;
    min_position_ = std::min(min_position_, e_pos);
    max_position_ = std::max(max_position_, e_pos);
    min_heading_ = std::min(min_heading_, e_head);
    max_heading_ = std::max(max_heading_, e_head);
  }
  long count() const { return count_; }
  double position_rmse() const {
    return count_ ? std::sqrt(sum_sq_position_ / static_cast<double>(count_)) : 0.0;
  }  ///< [m]
  double heading_rmse() const {
    return count_ ? std::sqrt(sum_sq_heading_ / static_cast<double>(count_)) : 0.0;
  }  ///< [rad]
  double min_position() const { return count_ ? min_position_ : 0.0; }
  double max_position() const { return count_ ? max_position_ : 0.0; }
  double min_heading() const { return count_ ? min_heading_ : 0.0; }
  double max_heading() const { return count_ ? max_heading_ : 0.0; }

 private:
  long count_ = 0;  // frames added
  double sum_sq_position_ = 0.0, sum_sq_heading_ = 0.0;
  double min_position_ = std::numeric_limits<double>::infinity(), max_position_ = 0.0;
  double min_heading_ = std::numeric_limits<double>::infinity(), max_heading_ = 0.0;
};

}  // namespace ilm
