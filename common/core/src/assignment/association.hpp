#pragma once
// Internal: the association step of one iteration (paper, "Data Association"): observations
// already transformed into the world by the current guess are matched to map landmarks, either by
// optimal assignment (ILM) or by nearest neighbour (ICP), per type or ignoring types.

#include <array>
#include <cstdint>
#include <vector>

#include "assignment/nearest_grid.hpp"
#include "ilm/core/assignment/assignment.hpp"
#include "ilm/core/estimation/ilm_config.hpp"
#include "ilm/core/model/field_map.hpp"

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

  /// True when no map landmark, of any type, is strictly closer to p_world than landmark `own`.
  bool is_nearest_landmark(const Eigen::Vector2d& p_world, int own) const;

  /// True when `landmark_of` (every observation matched, one to one) is the type-agnostic optimal
  /// assignment at these world positions (JV, ungated), found by completing it: the observations
  /// whose landmark is their nearest of any type keep it, which is a dual-feasible start, and the
  /// others are added back by augmenting paths over all landmarks; the result must be
  /// `landmark_of` again. Only the rows a search visits get their distances computed (as in
  /// associate()'s assignment). A tie may make it say false, never a wrong true;
  /// an unmatched observation or two holding one landmark is false.
  /// `nearest_of_type`: the caller knows each observation's landmark is strictly the nearest of its
  /// type (keeps_matching() said so for these positions and this matching); then an observation
  /// closer to it than half the way to the nearest landmark of another type needs no scan.
  bool is_typeless_optimum(const Eigen::Vector2d* p_world, int count, const int* landmark_of,
                           bool nearest_of_type = false);

  /// True when associate() with these arguments is certain to write exactly `landmark_of`, so the
  /// caller may skip it: every observation holds a landmark, within the gate, that is strictly the
  /// nearest of those it can be matched with (its type's, or all for identical matching), and no
  /// two hold the same one. Then each row's cheapest column is its own and distinct, which is the
  /// warm-started assignment with nothing to augment, and each nearest neighbour. False, not a
  /// prediction, for the Hungarian algorithm (it breaks near-ties on rooted costs).
  bool keeps_matching(const Eigen::Vector2d* p_world, int count, Association association, MatchingMode mode,
                      AssignmentMethod method, double gate, const int* landmark_of);

 private:
  /// The landmarks a subset of observations is matched against: map ids and, in the same order,
  /// their coordinates as separate x and y arrays so the distance loop vectorizes, and the grid
  /// of which of them can be nearest where (built once all are added).
  struct Columns {
    std::vector<int> ids;
    std::vector<double> x, y;
    NearestGrid grid;
    void add(int id, const Eigen::Vector2d& p) { ids.push_back(id), x.push_back(p.x()), y.push_back(p.y()); }
    void build_grid() { grid = NearestGrid(x.data(), y.data(), size()); }
    int size() const { return static_cast<int>(ids.size()); }
  };

  /// The first column, in column order, at the smallest squared distance from p, and that distance:
  /// what a scan of every column with `<` finds, from the grid's few candidates when it has them.
  /// -1 when no distance compares smaller than infinity.
  static int nearest_column(const Columns& cols, const Eigen::Vector2d& p, double& best_sq);
  /// True when no column but `own_id`'s (map id) is at most own_sq (its squared distance) from p:
  /// `own_id` is strictly the nearest of `cols`.
  static bool strictly_nearest(const Columns& cols, const Eigen::Vector2d& p, int own_id, double own_sq);

  /// True when no map landmark is strictly closer to p_world than own_sq (squared).
  bool none_closer(const Eigen::Vector2d& p_world, double own_sq) const;

  /// LinearAssignment::RowCosts for complete(): row i's distances to every column of rows_cols_,
  /// from observation rows_index_[i] (i itself when null) of rows_p_world_.
  static const double* row_costs(void* self, int row);

  /// associate()'s ungated JV assignment of the whole frame, typed or not, without a cost matrix
  /// (see there). False, with landmark_of all -1 again, when an observation has no finite distance:
  /// then the caller solves on the matrix.
  bool assign_from_nearest(const Eigen::Vector2d* p_world_guess, int count, bool identical, int* landmark_of);
  /// Completes the assignment of `rows` to `cols` from assign_from_nearest's start.
  void complete_contested(const Eigen::Vector2d* p_world_guess, const int* rows, int row_count,
                          const Columns& cols, int* landmark_of);

  /// Associates the observations `rows` with the landmarks `cols`.
  void associate_subset(const Eigen::Vector2d* p_world_guess, const int* rows, int row_count,
                        const Columns& cols, Association association, AssignmentMethod method, double gate,
                        int* landmark_of);

  Columns all_landmarks_;
  // Per map landmark: a point closer to it than this (squared) has it as its strictly nearest, of
  // any type and of its own type.
  std::vector<double> clear_radius_sq_, type_clear_radius_sq_;
  std::vector<double> other_type_clear_radius_sq_;  // the same for the landmarks of other types
  std::vector<LandmarkType> type_of_;               // per map landmark
  // Per map landmark: held already in this check (keeps_matching, is_typeless_optimum) when equal
  // to its stamp; a new stamp per check instead of clearing the array.
  std::vector<std::uint32_t> taken_;
  std::uint32_t taken_stamp_ = 0;
  std::uint32_t next_taken_stamp();
  // The scratch of is_typeless_optimum and assign_from_nearest, per row: the start, and whether
  // the row of cost_ holds its distances to the columns yet.
  std::vector<int> start_col_;
  std::vector<double> start_cost_;
  std::vector<char> row_ready_;
  // assign_from_nearest's start, per observation: its nearest column (-1: an earlier row took it)
  // and the squared distance to it.
  std::vector<int> nearest_col_;
  std::vector<double> nearest_sq_;
  // What row_costs() measures: from these positions (of these observations) to these columns.
  const Eigen::Vector2d* rows_p_world_ = nullptr;
  const int* rows_index_ = nullptr;
  const Columns* rows_cols_ = nullptr;
  std::array<Columns, kLandmarkTypeCount> landmarks_of_type_;
  std::vector<int> all_observations_;
  std::array<std::vector<int>, kLandmarkTypeCount> observations_of_type_;
  std::array<int, kLandmarkTypeCount> observation_count_of_type_{};
  std::vector<LandmarkType> observation_type_;
  int observation_count_ = 0;
  bool typed_rows_fit_ = true;  // no type has more of this frame's observations than landmarks
  LinearAssignment assignment_;
  std::vector<double> cost_;
  std::vector<int> row_to_col_;
};

}  // namespace ilm::detail
