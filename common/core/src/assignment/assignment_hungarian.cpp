// Kuhn-Munkres ("Hungarian") assignment with stars, primes and covers (paper, "Data Association";
// J. Munkres, "Algorithms for the assignment and transportation problems", 1957, with the
// rectangular extension of F. Bourgeois and J.-C. Lassalle, CACM 1971). Kept next to the
// Jonker-Volgenant solver for comparison and as an independent cross-check; it is O(n^4) here.
//
// Works on rows <= cols: only row minima are subtracted (a column may stay unassigned) and the
// algorithm stops once `rows` independent zeros are starred.
//
// Forbidden pairs stay +inf instead of being replaced by a big finite value: inf - h and inf + h
// are still inf, so a forbidden entry never becomes a zero. If every uncovered entry is forbidden,
// the covered lines (one per star, fewer than `rows`) cover all allowed pairs, and by Koenig's
// theorem no assignment of all rows exists, so the solver reports Infeasible exactly.

#include <algorithm>
#include <cstddef>
#include <limits>

#include "ilm/core/assignment/assignment.hpp"

namespace ilm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct HungarianState {
  double* matrix;
  int rows;
  int cols;
  int* star_col_of_row;
  int* star_row_of_col;
  int* prime_col_of_row;
  char* row_covered;
  char* col_covered;

  double& at(int i, int j) const { return matrix[static_cast<std::ptrdiff_t>(i) * cols + j]; }

  // Step 4 search: an uncovered zero, or false.
  bool find_uncovered_zero(int* zero_row, int* zero_col) const {
    for (int i = 0; i < rows; ++i) {
      if (row_covered[i]) continue;
      for (int j = 0; j < cols; ++j) {
        if (!col_covered[j] && at(i, j) == 0.0) {
          *zero_row = i;
          *zero_col = j;
          return true;
        }
      }
    }
    return false;
  }

  // Step 6: h = smallest uncovered value; add h to covered rows, subtract it from uncovered
  // columns. Entries in a covered row and an uncovered column are left untouched instead of
  // computing (x + h) - h, so existing zeros stay exactly zero. Returns false when h is +inf.
  bool adjust_by_smallest_uncovered() {
    double h = kInf;
    for (int i = 0; i < rows; ++i) {
      if (row_covered[i]) continue;
      for (int j = 0; j < cols; ++j) {
        if (!col_covered[j]) h = std::min(h, at(i, j));
      }
    }
    if (h == kInf) return false;
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        if (row_covered[i] && col_covered[j]) {
          at(i, j) += h;
        } else if (!row_covered[i] && !col_covered[j]) {
          at(i, j) -= h;
        }
      }
    }
    return true;
  }
};

}  // namespace

AssignmentStatus LinearAssignment::solve_hungarian(const double* cost, int rows, int cols, int* row_to_col) {
  HungarianState s{hungarian_matrix_.data(),
                   rows,
                   cols,
                   star_col_of_row_.data(),
                   star_row_of_col_.data(),
                   prime_col_of_row_.data(),
                   row_covered_.data(),
                   col_covered_.data()};
  std::copy(cost, cost + static_cast<std::ptrdiff_t>(rows) * cols, s.matrix);

  // Step 1: subtract each row's minimum. A row with only forbidden pairs can never be assigned.
  for (int i = 0; i < rows; ++i) {
    double* row = &s.at(i, 0);
    const double row_min = *std::min_element(row, row + cols);
    if (row_min == kInf) return AssignmentStatus::Infeasible;
    for (int j = 0; j < cols; ++j) row[j] -= row_min;
  }

  // Step 2: star a zero in each row whose column has no star yet.
  std::fill(s.star_col_of_row, s.star_col_of_row + rows, -1);
  std::fill(s.prime_col_of_row, s.prime_col_of_row + rows, -1);
  std::fill(s.row_covered, s.row_covered + rows, 0);
  std::fill(s.star_row_of_col, s.star_row_of_col + cols, -1);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      if (s.at(i, j) == 0.0 && s.star_row_of_col[j] < 0) {
        s.star_col_of_row[i] = j;
        s.star_row_of_col[j] = i;
        break;
      }
    }
  }

  int* const path_rows = path_rows_.data();
  int* const path_cols = path_cols_.data();
  for (;;) {
    // Step 3: cover every column holding a star; `rows` covered columns is an optimal assignment.
    int covered_cols = 0;
    for (int j = 0; j < cols; ++j) {
      s.col_covered[j] = s.star_row_of_col[j] >= 0 ? 1 : 0;
      covered_cols += s.col_covered[j];
    }
    if (covered_cols == rows) break;

    // Step 4: prime uncovered zeros. A prime in a row with a star covers that row and uncovers
    // the star's column; a prime in a row without a star starts an augmenting path (step 5).
    int zero_row = -1;
    int zero_col = -1;
    for (;;) {
      if (!s.find_uncovered_zero(&zero_row, &zero_col)) {
        if (!s.adjust_by_smallest_uncovered()) return AssignmentStatus::Infeasible;  // Step 6
        continue;
      }
      s.prime_col_of_row[zero_row] = zero_col;
      const int star_col = s.star_col_of_row[zero_row];
      if (star_col < 0) break;
      s.row_covered[zero_row] = 1;
      s.col_covered[star_col] = 0;
    }

    // Step 5: alternating path prime -> star in its column -> prime in the star's row -> ...,
    // ending at a prime whose column has no star. Unstar its stars, star its primes: one more star.
    int length = 1;
    path_rows[0] = zero_row;
    path_cols[0] = zero_col;
    for (;;) {
      const int star_row = s.star_row_of_col[path_cols[length - 1]];
      if (star_row < 0) break;
      path_rows[length] = star_row;
      path_cols[length] = path_cols[length - 1];
      path_rows[length + 1] = star_row;
      path_cols[length + 1] = s.prime_col_of_row[star_row];
      length += 2;
    }
    for (int k = 1; k < length; k += 2) {
      s.star_col_of_row[path_rows[k]] = -1;
      s.star_row_of_col[path_cols[k]] = -1;
    }
    for (int k = 0; k < length; k += 2) {
      s.star_col_of_row[path_rows[k]] = path_cols[k];
      s.star_row_of_col[path_cols[k]] = path_rows[k];
    }
    std::fill(s.prime_col_of_row, s.prime_col_of_row + rows, -1);
    std::fill(s.row_covered, s.row_covered + rows, 0);
  }

  std::copy(s.star_col_of_row, s.star_col_of_row + rows, row_to_col);
  return AssignmentStatus::Ok;
}

}  // namespace ilm
