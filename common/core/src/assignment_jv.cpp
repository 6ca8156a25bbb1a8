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
// Runs about eight times per localization frame, so it works only on preallocated scratch memory
// through raw pointers: no allocation, no exceptions. Measured alternatives that were slower on the
// target machine: branch-free selects in the scans, and a separate argmin pass per scan.

#include <algorithm>
#include <cstddef>
#include <limits>

#include "ilm/core/assignment.hpp"

namespace ilm {

AssignmentStatus LinearAssignment::solve_jv(const double* cost, int rows, int cols, int* row_to_col) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double* const u = u_.data();                // row potentials
  double* const v = v_.data();                // column potentials
  double* const shortest = shortest_.data();  // shortestPathCosts: tentative distance of each column
  int* const path = path_.data();             // predecessor row of each column on the shortest path
  int* const col4row = col4row_.data();
  int* const row4col = row4col_.data();
  // Columns not yet in SC occupy remaining[0, num_remaining); a column entering SC is swapped to
  // the tail, so remaining[num_remaining, cols) is SC in the order the columns were reached.
  int* const remaining = remaining_.data();

  std::fill(u, u + rows, 0.0);
  std::fill(v, v + cols, 0.0);
  std::fill(col4row, col4row + rows, -1);
  std::fill(row4col, row4col + cols, -1);

  for (int cur_row = 0; cur_row < rows; ++cur_row) {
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
      const double* const cost_row = cost + static_cast<std::ptrdiff_t>(cur_row) * cols;
      const double u_row = u[cur_row];
      for (int j = 0; j < cols; ++j) {
        const double dist = cost_row[j] - u_row - v[j];
        remaining[j] = j;
        path[j] = cur_row;
        shortest[j] = dist;
        if (dist < lowest || (dist == lowest && row4col[j] < 0)) {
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
      const int col = remaining[best];
      --num_remaining;
      remaining[best] = remaining[num_remaining];
      remaining[num_remaining] = col;
      const int row = row4col[col];
      if (row < 0) {
        sink = col;
        break;
      }
      // Relax the edges out of `row`, the new member of SR, and find the next closest column.
      const double* const cost_row = cost + static_cast<std::ptrdiff_t>(row) * cols;
      const double offset = min_val - u[row];
      lowest = kInf;
      best = -1;
      for (int k = 0; k < num_remaining; ++k) {
        const int j = remaining[k];
        const double reduced = offset + cost_row[j] - v[j];
        double dist = shortest[j];
        if (reduced < dist) {
          path[j] = row;
          shortest[j] = reduced;
          dist = reduced;
        }
        if (dist < lowest || (dist == lowest && row4col[j] < 0)) {
          lowest = dist;
          best = k;
        }
      }
    }

    // Dual update (Crouse 2016, after the search): u(cur_row) += min_val;
    // for every other row i in SR, u(i) += min_val - shortest(col4row(i)); for j in SC,
    // v(j) -= min_val - shortest(j). Rows of SR other than cur_row are exactly the rows matched to
    // the columns of SC, so one pass over SC does both.
    u[cur_row] += min_val;
    for (int k = num_remaining; k < cols; ++k) {
      const int j = remaining[k];
      const double delta = min_val - shortest[j];
      v[j] -= delta;
      const int matched_row = row4col[j];
      if (matched_row >= 0) u[matched_row] += delta;
    }

    // Augment: walk the predecessor rows back from the sink, flipping matched and unmatched edges.
    int col = sink;
    for (;;) {
      const int i = path[col];
      row4col[col] = i;
      const int previous_col = col4row[i];
      col4row[i] = col;
      if (i == cur_row) break;
      col = previous_col;
    }
  }

  std::copy(col4row, col4row + rows, row_to_col);
  return AssignmentStatus::Ok;
}

}  // namespace ilm
