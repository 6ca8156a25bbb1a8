#include "assignment/association.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ilm::detail {
namespace {

/// Calls visit(c) for every column of `cols` that can be nearest to (px, py): the grid's
/// candidates where it has them, else every column. A test that a nearest column would fail if
/// any column did ("none closer than", "none other as close as") is exact on these.
template <class Columns, class Visit>
void for_each_candidate(const Columns& cols, double px, double py, Visit&& visit) {
  if (const std::uint8_t* const candidates = cols.grid.candidates(px, py)) {
    for (int k = 0; k < NearestGrid::kSlots; ++k) visit(candidates[k]);
  } else {
    for (int c = 0; c < cols.size(); ++c) visit(c);
  }
}

}  // namespace

Associator::Associator(const FieldMap& map, int max_observations)
    : assignment_(max_observations, map.size()) {
  for (const auto& l : map.landmarks()) {
    all_landmarks_.add(l.id, l.p_world);
    landmarks_of_type_[static_cast<int>(l.type)].add(l.id, l.p_world);
  }
  all_landmarks_.build_grid();
  for (Columns& of_type : landmarks_of_type_) of_type.build_grid();
  // Half the distance to the nearest other landmark (of its type), squared, shrunk by a relative
  // 1e-9 that covers the rounding of the squared distances (about 1e-15 relative) many times over.
  const int n = all_landmarks_.size();
  clear_radius_sq_.assign(n, std::numeric_limits<double>::infinity());
  type_clear_radius_sq_.assign(n, std::numeric_limits<double>::infinity());
  other_type_clear_radius_sq_.assign(n, std::numeric_limits<double>::infinity());
  for (const auto& l : map.landmarks()) type_of_.push_back(l.type);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      if (a == b) continue;
      const double dx = all_landmarks_.x[a] - all_landmarks_.x[b],
                   dy = all_landmarks_.y[a] - all_landmarks_.y[b];
      const double radius_sq = 0.25 * (dx * dx + dy * dy) * (1.0 - 1e-9);
      clear_radius_sq_[a] = std::min(clear_radius_sq_[a], radius_sq);
      std::vector<double>& same_or_other =
          type_of_[a] == type_of_[b] ? type_clear_radius_sq_ : other_type_clear_radius_sq_;
      same_or_other[a] = std::min(same_or_other[a], radius_sq);
    }
  taken_.assign(n, 0u);
  all_observations_.resize(max_observations);
  start_col_.resize(max_observations);
  nearest_col_.resize(max_observations);
  nearest_sq_.resize(max_observations);
  start_cost_.resize(max_observations);
  row_ready_.resize(max_observations);
  observation_type_.resize(max_observations);
  for (auto& v : observations_of_type_) v.resize(max_observations);
  cost_.resize(static_cast<std::size_t>(max_observations) * map.size());
  row_to_col_.resize(max_observations);
}

std::uint32_t Associator::next_taken_stamp() {
  if (++taken_stamp_ == 0) {  // wrapped: forget every old mark
    std::fill(taken_.begin(), taken_.end(), 0u);
    taken_stamp_ = 1;
  }
  return taken_stamp_;
}

void Associator::set_frame_types(const LandmarkType* types, int count) {
  observation_count_ = count;
  observation_count_of_type_.fill(0);
  for (int i = 0; i < count; ++i) {
    all_observations_[i] = i;
    observation_type_[i] = types[i];
    const int t = static_cast<int>(types[i]);
    observations_of_type_[t][observation_count_of_type_[t]++] = i;
  }
  typed_rows_fit_ = true;
  for (int t = 0; t < kLandmarkTypeCount; ++t)
    typed_rows_fit_ = typed_rows_fit_ && observation_count_of_type_[t] <= landmarks_of_type_[t].size();
}

void Associator::associate(const Eigen::Vector2d* p_world_guess, int count, Association association,
                           MatchingMode mode, AssignmentMethod method, double gate, int* landmark_of) {
  for (int i = 0; i < count; ++i) landmark_of[i] = -1;
  const bool identical = mode == MatchingMode::Identical;
  if (association == Association::OptimalAssignment && method == AssignmentMethod::JonkerVolgenantCrouse &&
      !(gate > 0.0) && count == observation_count_ && count <= static_cast<int>(nearest_col_.size()) &&
      (identical ? count <= all_landmarks_.size() : typed_rows_fit_) &&
      assign_from_nearest(p_world_guess, count, identical, landmark_of))
    return;
  if (identical) {
    associate_subset(p_world_guess, all_observations_.data(), count, all_landmarks_, association, method,
                     gate, landmark_of);
    return;
  }
  for (int t = 0; t < kLandmarkTypeCount; ++t)
    associate_subset(p_world_guess, observations_of_type_[t].data(), observation_count_of_type_[t],
                     landmarks_of_type_[t], association, method, gate, landmark_of);
}

bool Associator::is_nearest_landmark(const Eigen::Vector2d& p_world, int own) const {
  const double own_dx = all_landmarks_.x[own] - p_world.x(), own_dy = all_landmarks_.y[own] - p_world.y();
  const double own_sq = own_dx * own_dx + own_dy * own_dy;
  // Closer to `own` than half the way to its nearest other landmark: by the triangle inequality
  // every other landmark is farther (most observations from a good pose; no loop over the map).
  return own_sq < clear_radius_sq_[own] || none_closer(p_world, own_sq);
}

int Associator::nearest_column(const Columns& cols, const Eigen::Vector2d& p, double& best_sq) {
  const double px = p.x(), py = p.y();
  double best = std::numeric_limits<double>::infinity();
  int col = -1;
  // The candidates are in column order, so `<` keeps the first of equal ones, as the scan does.
  if (const std::uint8_t* const candidates = cols.grid.candidates(px, py)) {
    for (int k = 0; k < NearestGrid::kSlots; ++k) {
      const int c = candidates[k];
      const double dx = cols.x[c] - px, dy = cols.y[c] - py;
      const double d_sq = dx * dx + dy * dy;
      // A mask, not `d_sq < best ? c : col`, which GCC compiles as a branch on the data here.
      col ^= (col ^ c) & -static_cast<int>(d_sq < best);
      best = d_sq < best ? d_sq : best;
    }
  } else {
    for (int c = 0; c < cols.size(); ++c) {
      const double dx = cols.x[c] - px, dy = cols.y[c] - py;
      const double d_sq = dx * dx + dy * dy;
      col = d_sq < best ? c : col;
      best = d_sq < best ? d_sq : best;
    }
  }
  best_sq = best;
  return col;
}

bool Associator::strictly_nearest(const Columns& cols, const Eigen::Vector2d& p, int own_id, double own_sq) {
  // Were another column at most own_sq away, a nearest one would be too: candidates suffice.
  const double px = p.x(), py = p.y();
  double others = 0.0;  // a double flag set by a select vectorizes; a bool does not
  for_each_candidate(cols, px, py, [&](int c) {
    const double dx = cols.x[c] - px, dy = cols.y[c] - py;
    others = dx * dx + dy * dy <= own_sq && cols.ids[c] != own_id ? 1.0 : others;
  });
  return others == 0.0;
}

bool Associator::none_closer(const Eigen::Vector2d& p_world, double own_sq) const {
  // `own` itself gives exactly own_sq, which is not strictly smaller, so it needs no exclusion.
  // A double flag set by a select vectorizes (as in costs_valid, assignment.cpp); a bool does not.
  // Were any landmark closer, a nearest one would be: candidates suffice.
  const double px = p_world.x(), py = p_world.y();
  double closer = 0.0;
  for_each_candidate(all_landmarks_, px, py, [&](int c) {
    const double dx = all_landmarks_.x[c] - px, dy = all_landmarks_.y[c] - py;
    closer = dx * dx + dy * dy < own_sq ? 1.0 : closer;
  });
  return closer == 0.0;
}

bool Associator::is_typeless_optimum(const Eigen::Vector2d* p_world, int count, const int* landmark_of,
                                     bool nearest_of_type) {
  // Strictly nearest of its type and closer than half the way to any landmark of another type:
  // by the triangle inequality strictly nearest of all. Otherwise, as is_nearest_landmark: closer
  // than half the way to any other landmark, or else a scan.
  const double* const known_clear_sq =
      nearest_of_type ? other_type_clear_radius_sq_.data() : clear_radius_sq_.data();
  const int cols = all_landmarks_.size();
  if (count > cols || count > static_cast<int>(start_col_.size())) return false;
  const std::uint32_t stamp = next_taken_stamp();
  bool all_nearest = true;
  for (int i = 0; i < count; ++i) {
    const int own = landmark_of[i];
    if (own < 0 || own >= cols || taken_[own] == stamp) return false;
    taken_[own] = stamp;
    // The same operations as row_costs(), so the start's reduced cost is exactly zero once rooted.
    const double dx = all_landmarks_.x[own] - p_world[i].x(), dy = all_landmarks_.y[own] - p_world[i].y();
    start_cost_[i] = dx * dx + dy * dy;  // squared until the completion needs it
    const bool nearest = start_cost_[i] < known_clear_sq[own] || none_closer(p_world[i], start_cost_[i]);
    start_col_[i] = nearest ? own : -1;
    row_ready_[i] = 0;
    all_nearest = all_nearest && start_col_[i] >= 0;
  }
  // Every observation holds its nearest landmark, one to one: that is the optimum (and the start).
  if (all_nearest) return true;
  for (int i = 0; i < count; ++i) start_cost_[i] = std::sqrt(start_cost_[i]);
  rows_p_world_ = p_world;
  rows_index_ = nullptr;
  rows_cols_ = &all_landmarks_;
  const AssignmentStatus status = assignment_.complete(count, cols, start_col_.data(), start_cost_.data(),
                                                       &Associator::row_costs, this, row_to_col_.data());
  rows_p_world_ = nullptr;
  rows_cols_ = nullptr;
  return status == AssignmentStatus::Ok && std::equal(landmark_of, landmark_of + count, row_to_col_.data());
}

const double* Associator::row_costs(void* self, int row) {
  Associator& a = *static_cast<Associator*>(self);
  const Columns& columns = *a.rows_cols_;
  const int cols = columns.size();
  double* const out = a.cost_.data() + static_cast<std::size_t>(row) * cols;
  if (!a.row_ready_[row]) {
    const Eigen::Vector2d& p = a.rows_p_world_[a.rows_index_ ? a.rows_index_[row] : row];
    const double px = p.x(), py = p.y();
    for (int c = 0; c < cols; ++c) {
      const double dx = columns.x[c] - px, dy = columns.y[c] - py;
      out[c] = std::sqrt(dx * dx + dy * dy);
    }
    a.row_ready_[row] = 1;
  }
  return out;
}

bool Associator::keeps_matching(const Eigen::Vector2d* p_world, int count, Association association,
                                MatchingMode mode, AssignmentMethod method, double gate,
                                const int* landmark_of) {
  const bool one_to_one = association == Association::OptimalAssignment;
  if ((one_to_one && method != AssignmentMethod::JonkerVolgenantCrouse) || count != observation_count_)
    return false;
  // associate_subset's gates: a nearest neighbour must be strictly under gate^2; the assignment's
  // row keeps its column while sqrt(d^2) <= gate, which d^2 < fl(gate^2) implies.
  const double gate_sq = gate > 0.0 ? gate * gate : std::numeric_limits<double>::infinity();
  const bool identical = mode == MatchingMode::Identical;
  const std::uint32_t stamp = next_taken_stamp();
  bool kept = true;
  for (int i = 0; i < count && kept; ++i) {
    const int own = landmark_of[i];
    if (own < 0 || own >= static_cast<int>(taken_.size()) || (one_to_one && taken_[own] == stamp) ||
        (!identical && type_of_[own] != observation_type_[i]))
      return false;
    taken_[own] = stamp;
    const double px = p_world[i].x(), py = p_world[i].y();
    // The same operations as associate_subset's distances, so equal inputs give equal bits.
    const double own_dx = all_landmarks_.x[own] - px, own_dy = all_landmarks_.y[own] - py;
    const double own_sq = own_dx * own_dx + own_dy * own_dy;
    if (!(own_sq < gate_sq)) return false;
    if (own_sq < (identical ? clear_radius_sq_[own] : type_clear_radius_sq_[own])) continue;
    // Outside the clear radius: no other candidate may be at most as far as `own`. A tie is not
    // kept: the scan would take the first of the tied columns.
    const Columns& cols = identical ? all_landmarks_ : landmarks_of_type_[static_cast<int>(type_of_[own])];
    kept = strictly_nearest(cols, p_world[i], own, own_sq);
  }
  return kept;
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
    // ICP: each observation takes its closest landmark, even one another observation already took;
    // with a gate, only one strictly closer than the gate.
    const double gate_sq = gated ? gate * gate : std::numeric_limits<double>::infinity();
    for (int r = 0; r < row_count; ++r) {
      double best_sq = 0.0;
      const int col = nearest_column(cols, p_world_guess[rows[r]], best_sq);
      landmark_of[rows[r]] = col >= 0 && best_sq < gate_sq ? cols.ids[col] : -1;
    }
    return;
  }
  // ILM: one-to-one assignment minimizing the summed distance (the paper's C_ij), on the matrix
  // of distances (ungated JV from the grid instead: assign_from_nearest). From a good guess most
  // observations' nearest landmark is wanted by no other observation, and those take it without
  // a search and without a square root.
  for (int r = 0; r < row_count; ++r)
    squared_distances(p_world_guess[rows[r]], cost_.data() + static_cast<std::size_t>(r) * col_count);
  AssignmentStatus status;
  if (method == AssignmentMethod::JonkerVolgenantCrouse) {
    status = assignment_.solve_squared(cost_.data(), row_count, col_count, gate, row_to_col_.data());
  } else {
    // The Hungarian algorithm reduces every row first: it needs all of the distances.
    Eigen::Map<Eigen::ArrayXd> costs(cost_.data(), static_cast<Eigen::Index>(row_count) * col_count);
    costs = costs.sqrt();
    const CostMatrixView view{cost_.data(), row_count, col_count};
    status = gated ? assignment_.solve_gated(view, gate, row_to_col_.data(), method)
                   : assignment_.solve(view, row_to_col_.data(), method);
  }
  if (status != AssignmentStatus::Ok) return;  // cannot happen: checked inputs give finite distances
  for (int r = 0; r < row_count; ++r)
    if (row_to_col_[r] >= 0) landmark_of[rows[r]] = cols.ids[row_to_col_[r]];
}

// LinearAssignment::solve_squared's ungated JV, step for step, with its cost matrix computed only
// where it is read, for every type's observations in one pass. Each row's cheapest column comes
// from the grid (row_minima on the squares: the first of equal ones); in row order a row takes it
// unless an earlier row did, and where some did, that type's rows are completed from that start
// by augmenting paths (complete_contested). So the result is solve_squared's, bit for bit, per
// type, and a frame with no contested landmark computes kSlots distances per observation
// instead of a matrix.
bool Associator::assign_from_nearest(const Eigen::Vector2d* p_world_guess, int count, bool identical,
                                     int* landmark_of) {
  const std::uint32_t stamp = next_taken_stamp();
  unsigned contested = 0;  // bit t: type t (bit 0 when identical) has a row whose column was taken
  for (int i = 0; i < count; ++i) {
    const int type = identical ? 0 : static_cast<int>(observation_type_[i]);
    const Columns& cols = identical ? all_landmarks_ : landmarks_of_type_[type];
    double best_sq = 0.0;
    const int col = nearest_column(cols, p_world_guess[i], best_sq);
    if (col < 0) {  // no finite distance (not from checked inputs): the matrix path, from scratch
      std::fill(landmark_of, landmark_of + i, -1);
      return false;
    }
    const int id = cols.ids[col];  // ids are distinct across types: one stamp serves them all
    const bool taken = taken_[id] == stamp;
    taken_[id] = stamp;
    landmark_of[i] = taken ? -1 : id;
    nearest_col_[i] = taken ? -1 : col;
    nearest_sq_[i] = best_sq;
    contested |= static_cast<unsigned>(taken) << type;
  }
  if (contested == 0) return true;
  if (identical) {
    complete_contested(p_world_guess, all_observations_.data(), count, all_landmarks_, landmark_of);
    return true;
  }
  for (int t = 0; t < kLandmarkTypeCount; ++t)
    if ((contested >> t) & 1u)
      complete_contested(p_world_guess, observations_of_type_[t].data(), observation_count_of_type_[t],
                         landmarks_of_type_[t], landmark_of);
  return true;
}

// solve_jv_squared's search from its warm start: settled rows at u = the root of their cheapest
// square, v = 0, the others free in row order (complete(): the same augment_rows), each row's
// distances rooted when a search first reaches it.
void Associator::complete_contested(const Eigen::Vector2d* p_world_guess, const int* rows, int row_count,
                                    const Columns& cols, int* landmark_of) {
  for (int r = 0; r < row_count; ++r) {
    start_col_[r] = nearest_col_[rows[r]];
    start_cost_[r] = std::sqrt(nearest_sq_[rows[r]]);
    row_ready_[r] = 0;
  }
  rows_p_world_ = p_world_guess;
  rows_index_ = rows;
  rows_cols_ = &cols;
  const AssignmentStatus status =
      assignment_.complete(row_count, cols.size(), start_col_.data(), start_cost_.data(),
                           &Associator::row_costs, this, row_to_col_.data());
  rows_p_world_ = nullptr;
  rows_index_ = nullptr;
  rows_cols_ = nullptr;
  // (Not Ok cannot happen: finite distances, rows <= cols. Then, as solve_squared's caller, none.)
  for (int r = 0; r < row_count; ++r)
    landmark_of[rows[r]] =
        status == AssignmentStatus::Ok && row_to_col_[r] >= 0 ? cols.ids[row_to_col_[r]] : -1;
}

}  // namespace ilm::detail
