#pragma once
// Internal: the association step of one iteration (paper, "Data Association"): observations
// already transformed into the world by the current guess are matched to map landmarks, either by
// optimal assignment (ILM) or by nearest neighbour (ICP), per type or ignoring types.

#include <array>
#include <vector>

#include "ilm/core/assignment.hpp"
#include "ilm/core/field_map.hpp"
#include "ilm/core/ilm_config.hpp"

namespace ilm::detail {

class Associator {
 public:
  Associator(const FieldMap& map, int max_observations);

  /// Groups the frame's observations by type; call once per frame before associate().
  void set_frame_types(const LandmarkType* types, int count);

  /// Writes landmark_of[i] = matched map id or -1 for every observation i, given the observations'
  /// world positions under the current guess. `gate` <= 0 disables gating.
  void associate(const Eigen::Vector2d* p_world_guess, int count, Association association, MatchingMode mode,
                 AssignmentMethod method, double gate, int* landmark_of);

 private:
  /// Associates the observations `rows` with the landmarks `cols` (map ids).
  void associate_subset(const Eigen::Vector2d* p_world_guess, const int* rows, int row_count, const int* cols,
                        int col_count, Association association, AssignmentMethod method, double gate,
                        int* landmark_of);

  std::vector<Eigen::Vector2d> landmark_positions_;
  std::vector<int> all_landmarks_;
  std::array<std::vector<int>, kLandmarkTypeCount> landmarks_of_type_;
  std::vector<int> all_observations_;
  std::array<std::vector<int>, kLandmarkTypeCount> observations_of_type_;
  std::array<int, kLandmarkTypeCount> observation_count_of_type_{};
  int observation_count_ = 0;
  LinearAssignment assignment_;
  std::vector<double> cost_;
  std::vector<int> row_to_col_;
};

}  // namespace ilm::detail
