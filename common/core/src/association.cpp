#include "association.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ilm::detail {

Associator::Associator(const FieldMap& map, int max_observations)
    : assignment_(max_observations, map.size()) {
  for (const auto& l : map.landmarks()) {
    all_landmarks_.add(l.id, l.p_world);
    landmarks_of_type_[static_cast<int>(l.type)].add(l.id, l.p_world);
    landmarks_finite_ = landmarks_finite_ && l.p_world.allFinite();
  }
  all_observations_.resize(max_observations);
  for (auto& v : observations_of_type_) v.resize(max_observations);
  cost_.resize(static_cast<std::size_t>(max_observations) * map.size());
  row_to_col_.resize(max_observations);
  column_stamp_.assign(map.size(), 0u);
}

void Associator::set_frame_types(const LandmarkType* types, int count) {
  observation_count_ = count;
  observation_count_of_type_.fill(0);
  for (int i = 0; i < count; ++i) {
    all_observations_[i] = i;
    const int t = static_cast<int>(types[i]);
    observations_of_type_[t][observation_count_of_type_[t]++] = i;
  }
}

void Associator::associate(const Eigen::Vector2d* p_world_guess, int count, Association association,
                           MatchingMode mode, AssignmentMethod method, double gate, int* landmark_of) {
  for (int i = 0; i < count; ++i) landmark_of[i] = -1;
  if (mode == MatchingMode::Identical) {
    associate_subset(p_world_guess, all_observations_.data(), count, all_landmarks_, association, method,
                     gate, landmark_of);
    return;
  }
  for (int t = 0; t < kLandmarkTypeCount; ++t)
    associate_subset(p_world_guess, observations_of_type_[t].data(), observation_count_of_type_[t],
                     landmarks_of_type_[t], association, method, gate, landmark_of);
}

void Associator::associate_subset(const Eigen::Vector2d* p_world_guess, const int* rows, int row_count,
                                  const Columns& cols, Association association, AssignmentMethod method,
                                  double gate, int* landmark_of) {
  const int col_count = cols.size();
  if (row_count == 0 || col_count == 0) return;
  const bool gated = gate > 0.0;
  const double* const col_x = cols.x.data();
  const double* const col_y = cols.y.data();
  // Squared distance of a landmark to p, exactly as (l.p_world - p).squaredNorm() evaluates it:
  // (lx - px)^2 + (ly - py)^2, one rounding per operation.
  const auto squared_distances = [&](const Eigen::Vector2d& p, double* out) {
    const double px = p.x(), py = p.y();
    for (int c = 0; c < col_count; ++c) {
      const double dx = col_x[c] - px, dy = col_y[c] - py;
      out[c] = dx * dx + dy * dy;
    }
  };
  if (association == Association::NearestNeighbour) {
    // ICP: each observation takes its closest landmark, even one another observation already took.
    for (int r = 0; r < row_count; ++r) {
      double* d_sq = cost_.data();
      squared_distances(p_world_guess[rows[r]], d_sq);
      int best = -1;
      double best_sq = gated ? gate * gate : std::numeric_limits<double>::infinity();
      for (int c = 0; c < col_count; ++c)
        if (d_sq[c] < best_sq) best_sq = d_sq[c], best = cols.ids[c];
      landmark_of[rows[r]] = best;
    }
    return;
  }
  // ILM: one-to-one assignment minimizing the summed distance (the paper's C_ij).
  //
  // Fast path, exact: the sum of the row minima is a lower bound of every assignment's cost, so if
  // every row's cheapest option is unique and no two rows pick the same real column, picking the
  // row minima is the optimal assignment, and the only one. With a gate the row's own "unmatched"
  // option at cost `gate` (its private dummy column in LinearAssignment::solve_gated) is one of its
  // options. Both solvers return exactly this assignment then (JV augments every row straight to
  // its strict minimum with v = 0; Hungarian's row reduction leaves one zero per row, in distinct
  // columns), so skipping them changes nothing, and the m square roots of a row are replaced by
  // two. Ties, two rows wanting one column, or a possible NaN fall back to the full solver.
  // Without a gate and with more rows than columns two rows always share a column (pigeonhole).
  const bool solver_gated = gated && std::isfinite(gate);  // solve_gated's own test
  // Finite coordinates give no NaN distance (at worst +inf on overflow, which the solvers treat as
  // a forbidden pair and the fast path as a cost that never wins); a NaN is left to the solver.
  bool row_minima_assignment = (solver_gated || row_count <= col_count) && landmarks_finite_;
  if (++stamp_ == 0) {  // wrapped around: old stamps could collide with the new ones
    std::fill(column_stamp_.begin(), column_stamp_.end(), 0u);
    stamp_ = 1;
  }
  for (int r = 0; r < row_count; ++r) {
    const Eigen::Vector2d& p = p_world_guess[rows[r]];
    double* cost_row = cost_.data() + static_cast<std::size_t>(r) * col_count;
    squared_distances(p, cost_row);
    if (!row_minima_assignment) continue;  // the full solver needs every row's distances
    // Smallest and second smallest squared distance: sqrt is monotone, so the row's cheapest cost
    // is the root of its smallest squared distance.
    double best_sq = std::numeric_limits<double>::infinity();
    double second_sq = best_sq;
    int best = -1;
    for (int c = 0; c < col_count; ++c) {
      const double d_sq = cost_row[c];
      if (d_sq < best_sq) {
        second_sq = best_sq;
        best_sq = d_sq;
        best = c;
      } else if (d_sq < second_sq) {
        second_sq = d_sq;
      }
    }
    // The solvers compare sqrt(d_sq) (what .norm() computes): two squared distances may round to
    // one root, so strictness is decided on the roots the solvers would see.
    const double best_cost = std::sqrt(best_sq);
    if (!p.allFinite()) {
      row_minima_assignment = false;
    } else if (solver_gated && gate < best_cost) {
      row_to_col_[r] = -1;  // the row's own dummy is strictly cheapest
    } else if (best >= 0 && best_cost < std::sqrt(second_sq) && (!solver_gated || best_cost < gate) &&
               column_stamp_[best] != stamp_) {
      column_stamp_[best] = stamp_;
      row_to_col_[r] = best;
    } else {
      row_minima_assignment = false;  // a tie, or a column two rows want: solve it properly
    }
  }
  if (!row_minima_assignment) {
    // Full solver on the distances: .norm() is sqrt(squaredNorm()), and a packet sqrt is as
    // correctly rounded as the scalar one, so these are the same bits.
    Eigen::Map<Eigen::ArrayXd> costs(cost_.data(), static_cast<Eigen::Index>(row_count) * col_count);
    costs = costs.sqrt();
    const CostMatrixView view{cost_.data(), row_count, col_count};
    const AssignmentStatus status = gated ? assignment_.solve_gated(view, gate, row_to_col_.data(), method)
                                          : assignment_.solve(view, row_to_col_.data(), method);
    if (status != AssignmentStatus::Ok) return;  // finite costs: cannot happen; leave unmatched
  }
  for (int r = 0; r < row_count; ++r)
    if (row_to_col_[r] >= 0) landmark_of[rows[r]] = cols.ids[row_to_col_[r]];
}

}  // namespace ilm::detail
