#include "association.hpp"

#include <limits>

namespace ilm::detail {

Associator::Associator(const FieldMap& map, int max_observations)
    : assignment_(max_observations, map.size()) {
  for (const auto& l : map.landmarks()) {
    landmark_positions_.push_back(l.p_world);
    all_landmarks_.push_back(l.id);
    landmarks_of_type_[static_cast<int>(l.type)].push_back(l.id);
  }
  all_observations_.resize(max_observations);
  for (auto& v : observations_of_type_) v.resize(max_observations);
  cost_.resize(static_cast<std::size_t>(max_observations) * map.size());
  row_to_col_.resize(max_observations);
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
    associate_subset(p_world_guess, all_observations_.data(), count, all_landmarks_.data(),
                     static_cast<int>(all_landmarks_.size()), association, method, gate, landmark_of);
    return;
  }
  for (int t = 0; t < kLandmarkTypeCount; ++t)
    associate_subset(p_world_guess, observations_of_type_[t].data(), observation_count_of_type_[t],
                     landmarks_of_type_[t].data(), static_cast<int>(landmarks_of_type_[t].size()),
                     association, method, gate, landmark_of);
}

void Associator::associate_subset(const Eigen::Vector2d* p_world_guess, const int* rows, int row_count,
                                  const int* cols, int col_count, Association association,
                                  AssignmentMethod method, double gate, int* landmark_of) {
  if (row_count == 0 || col_count == 0) return;
  const bool gated = gate > 0.0;
  if (association == Association::NearestNeighbour) {
    // ICP: each observation takes its closest landmark, even one another observation already took.
    for (int r = 0; r < row_count; ++r) {
      const Eigen::Vector2d& p = p_world_guess[rows[r]];
      int best = -1;
      double best_sq = gated ? gate * gate : std::numeric_limits<double>::infinity();
      for (int c = 0; c < col_count; ++c) {
        const double d_sq = (landmark_positions_[cols[c]] - p).squaredNorm();
        if (d_sq < best_sq) best_sq = d_sq, best = cols[c];
      }
      landmark_of[rows[r]] = best;
    }
    return;
  }
  // ILM: one-to-one assignment minimizing the summed distance (the paper's C_ij).
  for (int r = 0; r < row_count; ++r) {
    const Eigen::Vector2d& p = p_world_guess[rows[r]];
    double* cost_row = cost_.data() + static_cast<std::size_t>(r) * col_count;
    for (int c = 0; c < col_count; ++c) cost_row[c] = (landmark_positions_[cols[c]] - p).norm();
  }
  const CostMatrixView view{cost_.data(), row_count, col_count};
  const AssignmentStatus status = gated ? assignment_.solve_gated(view, gate, row_to_col_.data(), method)
                                        : assignment_.solve(view, row_to_col_.data(), method);
  if (status != AssignmentStatus::Ok) return;  // finite costs: cannot happen; leave unmatched
  for (int r = 0; r < row_count; ++r)
    if (row_to_col_[r] >= 0) landmark_of[rows[r]] = cols[row_to_col_[r]];
}

}  // namespace ilm::detail
