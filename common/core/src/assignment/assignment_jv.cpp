// Shortest augmenting path Jonker-Volgenant for rectangular problems (paper, "Data Association";
// D. F. Crouse, "On implementing 2D rectangular assignment algorithms", IEEE TAES 52(4), 2016,
// the shortest augmenting path algorithm with its rectangular dual conditions).
//
// Rows are added one at a time. For each new (free) row a Dijkstra-like search over the columns,
// using reduced costs c(i, j) - u(i) - v(j) that the dual potentials keep non-negative on every
// edge out of an already assigned row, finds the cheapest alternating path to a free column. The
// path is augmented and the potentials are updated so the new matching stays complementary
// slack. The potentials v(j) of never visited columns stay 0, which is the extra dual condition
// that makes the rectangular (rows < cols) optimum exact (Crouse 2016).
//
// Runs several times per localization frame, so it works only on preallocated scratch memory
// through raw pointers: no allocation, no exceptions. Measured alternatives that were slower on the
// target machine: branch-free selects in the scans, and a separate argmin pass per scan.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "ilm/core/assignment/assignment.hpp"

namespace ilm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The solver state shared by both entry points (pointers into LinearAssignment's scratch).
struct JvState {
  double* u;         // row potentials
  double* v;         // column potentials
  double* shortest;  // shortestPathCosts: tentative distance of each column
  int* path;         // predecessor row of each column on the shortest path
  int* col4row;
  int* row4col;
  // Columns not yet in SC occupy remaining[0, num_remaining); a column entering SC is swapped to
  // the tail, so remaining[num_remaining, cols) is SC in the order the columns were reached.
  int* remaining;
};

/// Each row's smallest entry among its first `cols` (the first of equal ones; kInf and -1 when
/// none compares smaller, as with NaN). Four rows at a time: a row's scan is a chain of dependent
/// compares, and interleaving four independent chains lets the CPU overlap them (one row at a
/// time this was a tenth of the frame time, and most of a type-agnostic association's).
void row_minima(const double* cost, int rows, int stride, int cols, double* min_value, int* min_col) {
  int i = 0;
  for (; i + 4 <= rows; i += 4) {
    const double* const r0 = cost + static_cast<std::ptrdiff_t>(i) * stride;
    const double* const r1 = r0 + stride;
    const double* const r2 = r1 + stride;
    const double* const r3 = r2 + stride;
    double b0 = kInf, b1 = kInf, b2 = kInf, b3 = kInf;
    int k0 = -1, k1 = -1, k2 = -1, k3 = -1;
    for (int j = 0; j < cols; ++j) {
      if (r0[j] < b0) b0 = r0[j], k0 = j;
      if (r1[j] < b1) b1 = r1[j], k1 = j;
      if (r2[j] < b2) b2 = r2[j], k2 = j;
      if (r3[j] < b3) b3 = r3[j], k3 = j;
    }
    min_value[i] = b0, min_value[i + 1] = b1, min_value[i + 2] = b2, min_value[i + 3] = b3;
    min_col[i] = k0, min_col[i + 1] = k1, min_col[i + 2] = k2, min_col[i + 3] = k3;
  }
  for (; i < rows; ++i) {
    const double* const r = cost + static_cast<std::ptrdiff_t>(i) * stride;
    double b = kInf;
    int k = -1;
    for (int j = 0; j < cols; ++j)
      if (r[j] < b) b = r[j], k = j;
    min_value[i] = b, min_col[i] = k;
  }
}

/// All ones when a column at `dist` replaces the closest one so far (at `lowest`): closer, or as close
/// and free (a free column ends the search); never for NaN. Integer bits of one-flag compares
/// (`<=` for "as close", not `==`, which needs two flags), as a mask for a select the compiler
/// cannot turn into a branch.
inline int closer_mask(double dist, double lowest, int matched_row) {
  const int closer = dist < lowest, as_close = dist <= lowest, free = matched_row < 0;
  return -(closer | (as_close & free));
}

/// Adds `free_rows` one at a time to the complementary slack partial assignment in `s` (Crouse
/// 2016). `row_costs(i)` gives row i's `cols` costs; it is called once per row before that row's
/// edges are first relaxed, so a caller can prepare rows lazily.
/// How augment_rows relaxes an edge: Branches where the search runs warm on costs the predictors
/// learn (a solve from scratch, many searches per call), Selects where it runs once or twice per
/// call of a localization frame, right after other work (an aMCL update) made the predictors
/// forget it: there a branch on data mispredicted about one time in four (callgrind
/// --branch-sim). The comparisons, and so the results, are the same.
enum class Relax { Branches, Selects };

template <Relax kRelax, class RowCosts>
AssignmentStatus augment_rows(const JvState& s, int cols, const int* free_rows, int free_count,
                              RowCosts&& row_costs) {
  for (int f = 0; f < free_count; ++f) {
    const int cur_row = free_rows[f];
    // Shortest augmenting path search from cur_row (Crouse 2016): SR = {cur_row}, SC = {}. Each
    // step moves the closest unvisited column into SC; if it is free it ends the path (the sink),
    // otherwise its matched row joins SR and the edges out of that row are relaxed. Among equally
    // close columns a free one is preferred because it ends the search sooner; that only breaks
    // ties, the result stays optimal. `lowest`/`best` track the closest unvisited column.
    double lowest = kInf;
    int best = -1;
    {
      // Relax the edges out of cur_row. Every column is unvisited at infinite distance here, so
      // the per-row reset of shortest, path and remaining is fused into this scan.
      const double* const cost_row = row_costs(cur_row);
      const double u_row = s.u[cur_row];
      for (int j = 0; j < cols; ++j) {
        const double dist = cost_row[j] - u_row - s.v[j];
        s.remaining[j] = j;
        s.path[j] = cur_row;
        s.shortest[j] = dist;
        if constexpr (kRelax == Relax::Selects) {
          best ^= (best ^ j) & closer_mask(dist, lowest, s.row4col[j]);
          lowest = dist < lowest ? dist : lowest;  // as close: the same value
        } else if (dist < lowest || (dist == lowest && s.row4col[j] < 0)) {
          lowest = dist;
          best = j;
        }
      }
    }
    int num_remaining = cols;
    double min_val = 0.0;  // distance of the column that entered SC last
    int sink = -1;
    for (;;) {
      // Every unvisited column is unreachable through allowed pairs: the rows in SR have only the
      // |SR| - 1 columns of SC as neighbours, so by Hall's theorem no assignment of all rows exists.
      if (best < 0 || lowest == kInf) return AssignmentStatus::Infeasible;
      min_val = lowest;
      const int col = s.remaining[best];
      --num_remaining;
      s.remaining[best] = s.remaining[num_remaining];
      s.remaining[num_remaining] = col;
      const int row = s.row4col[col];
      if (row < 0) {
        sink = col;
        break;
      }
      // Relax the edges out of `row`, the new member of SR, and find the next closest column.
      const double* const cost_row = row_costs(row);
      const double offset = min_val - s.u[row];
      lowest = kInf;
      best = -1;
      for (int k = 0; k < num_remaining; ++k) {
        const int j = s.remaining[k];
        const double reduced = offset + cost_row[j] - s.v[j];
        if constexpr (kRelax == Relax::Selects) {
          // Written so that the compiler finds no branch to make: min-style selects and a mask.
          const double old_dist = s.shortest[j];
          const int shorter_mask = -static_cast<int>(reduced < old_dist);
          s.path[j] ^= (s.path[j] ^ row) & shorter_mask;
          const double dist = reduced < old_dist ? reduced : old_dist;
          s.shortest[j] = dist;
          best ^= (best ^ k) & closer_mask(dist, lowest, s.row4col[j]);
          lowest = dist < lowest ? dist : lowest;  // as close: the same value
        } else {
          double dist = s.shortest[j];
          if (reduced < dist) {
            s.path[j] = row;
            s.shortest[j] = reduced;
            dist = reduced;
          }
          if (dist < lowest || (dist == lowest && s.row4col[j] < 0)) {
            lowest = dist;
            best = k;
          }
        }
      }
    }

    // Dual update (Crouse 2016, after the search): u(cur_row) += min_val;
    // for every other row i in SR, u(i) += min_val - shortest(col4row(i)); for j in SC,
    // v(j) -= min_val - shortest(j). Rows of SR other than cur_row are exactly the rows matched to
    // the columns of SC, so one pass over SC does both.
    s.u[cur_row] += min_val;
    for (int k = num_remaining; k < cols; ++k) {
      const int j = s.remaining[k];
      const double delta = min_val - s.shortest[j];
      s.v[j] -= delta;
      const int matched_row = s.row4col[j];
      if (matched_row >= 0) s.u[matched_row] += delta;
    }

    // Augment: walk the predecessor rows back from the sink, flipping matched and unmatched edges.
    int col = sink;
    for (;;) {
      const int i = s.path[col];
      s.row4col[col] = i;
      const int previous_col = s.col4row[i];
      s.col4row[i] = col;
      if (i == cur_row) break;
      col = previous_col;
    }
  }
  return AssignmentStatus::Ok;
}

}  // namespace

AssignmentStatus LinearAssignment::solve_jv(const double* cost, int rows, int cols, int* row_to_col) {
  const JvState s{u_.data(),       v_.data(),       shortest_.data(), path_.data(),
                  col4row_.data(), row4col_.data(), remaining_.data()};
  std::fill(s.u, s.u + rows, 0.0);
  std::fill(s.v, s.v + cols, 0.0);
  std::fill(s.col4row, s.col4row + rows, -1);
  std::fill(s.row4col, s.row4col + cols, -1);
  int* const free_rows = free_rows_.data();
  for (int i = 0; i < rows; ++i) free_rows[i] = i;
  const AssignmentStatus status = augment_rows<Relax::Branches>(
      s, cols, free_rows, rows, [&](int i) { return cost + static_cast<std::ptrdiff_t>(i) * cols; });
  if (status != AssignmentStatus::Ok) return status;
  std::copy(s.col4row, s.col4row + rows, row_to_col);
  return AssignmentStatus::Ok;
}

// Warm start: a row that takes its cheapest column c with u(i) = cost(i, c) and every v = 0
// leaves every reduced cost cost(i, j) - u(i) - v(j) >= 0 and zero on the taken pairs, which is
// the state augment_rows keeps (unvisited columns at v = 0 included). So any rows holding their
// cheapest columns, one row per column, are a valid start, and only the rows that lost their
// column to an earlier row are augmented. Roots are monotone, so the cheapest column is found on
// the squares; a row is rooted only when a search relaxes its edges. Most calls (a few
// observations of one type) augment no row, so the state the search needs is set up only then.
AssignmentStatus LinearAssignment::solve_jv_squared(double* cost, int rows, int stride, int squared_cols,
                                                    int* row_to_col) {
  const JvState s{u_.data(),       v_.data(),       shortest_.data(), path_.data(),
                  col4row_.data(), row4col_.data(), remaining_.data()};
  std::fill(s.row4col, s.row4col + stride, -1);
  // Each row's cheapest square (the first one among equals). u holds the square and col4row the
  // column until the row is settled below.
  row_minima(cost, rows, stride, squared_cols, s.u, s.col4row);
  const bool has_final_costs = stride > squared_cols;
  int* const free_rows = free_rows_.data();
  int free_count = 0;
  for (int i = 0; i < rows; ++i) {
    const double best_sq = s.u[i];
    int best = s.col4row[i];
    // A negative square is the row's minimum if there is one. (A NaN never compares smaller, so
    // it is never taken, nor is it later: its reduced costs are NaN, which no search selects.)
    if (best_sq < 0.0) return AssignmentStatus::InvalidCost;
    if (has_final_costs) {
      // Then among the final costs (the gate's dummy columns, at most one of them finite).
      const double* const row = cost + static_cast<std::ptrdiff_t>(i) * stride;
      double best_cost = std::sqrt(best_sq);
      for (int j = squared_cols; j < stride; ++j)
        if (row[j] < best_cost) best_cost = row[j], best = j;
      s.u[i] = best_cost;
    }
    if (best < 0 || s.row4col[best] >= 0) {
      // All forbidden, or its column is taken: augment it below.
      s.col4row[i] = -1;
      s.u[i] = 0.0;
      free_rows[free_count++] = i;
      continue;
    }
    s.col4row[i] = best;
    s.row4col[best] = i;
  }
  if (free_count > 0) {
    // Without final costs a settled row's u is still its square: its root is u (the warm start).
    if (!has_final_costs)
      for (int i = 0; i < rows; ++i) s.u[i] = std::sqrt(s.u[i]);
    std::fill(s.v, s.v + stride, 0.0);
    char* const rooted = rooted_.data();
    std::fill(rooted, rooted + rows, 0);
    const AssignmentStatus status =
        augment_rows<Relax::Selects>(s, stride, free_rows, free_count, [&](int i) {
          double* const row = cost + static_cast<std::ptrdiff_t>(i) * stride;
          if (!rooted[i]) {
            for (int j = 0; j < squared_cols; ++j) row[j] = std::sqrt(row[j]);
            rooted[i] = 1;
          }
          return static_cast<const double*>(row);
        });
    if (status != AssignmentStatus::Ok) return status;
  }
  std::copy(s.col4row, s.col4row + rows, row_to_col);
  return AssignmentStatus::Ok;
}

AssignmentStatus LinearAssignment::complete(int rows, int cols, const int* start_col,
                                            const double* start_cost, RowCosts costs, void* context,
                                            int* row_to_col) {
  if (rows < 0 || cols < 0 ||
      (rows > 0 &&
       (start_col == nullptr || start_cost == nullptr || costs == nullptr || row_to_col == nullptr)))
    return AssignmentStatus::InvalidCost;
  if (rows > max_rows_ || cols > max_cols_) return AssignmentStatus::TooLarge;
  if (rows > cols) return AssignmentStatus::Infeasible;
  const JvState s{u_.data(),       v_.data(),       shortest_.data(), path_.data(),
                  col4row_.data(), row4col_.data(), remaining_.data()};
  std::fill(s.row4col, s.row4col + cols, -1);
  std::fill(s.v, s.v + cols, 0.0);
  int* const free_rows = free_rows_.data();
  int free_count = 0;
  for (int i = 0; i < rows; ++i) {
    const int j = start_col[i];
    if (j < 0) {
      s.col4row[i] = -1;
      s.u[i] = 0.0;
      free_rows[free_count++] = i;
      continue;
    }
    if (j >= cols || s.row4col[j] >= 0 || !(start_cost[i] >= 0.0)) return AssignmentStatus::InvalidCost;
    s.col4row[i] = j;
    s.row4col[j] = i;
    s.u[i] = start_cost[i];
  }
  const AssignmentStatus status =
      augment_rows<Relax::Selects>(s, cols, free_rows, free_count, [&](int i) { return costs(context, i); });
  if (status != AssignmentStatus::Ok) return status;
  std::copy(s.col4row, s.col4row + rows, row_to_col);
  return AssignmentStatus::Ok;
}

}  // namespace ilm
