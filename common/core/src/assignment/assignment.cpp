// Front end of the linear assignment solver (paper, "Data Association"): validation, the
// transposition that lets both algorithms assume rows <= cols, and the gated augmentation.
// The algorithms themselves live in assignment_jv.cpp and assignment_hungarian.cpp.

#include "ilm/core/assignment/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace ilm {
namespace {

std::size_t to_size(int n) {
  return static_cast<std::size_t>(std::max(n, 0));
}

void fill_unassigned(int* row_to_col, int rows) {
  if (row_to_col == nullptr) return;
  std::fill(row_to_col, row_to_col + std::max(rows, 0), -1);
}

// Checks everything except the cost values; returns Ok when the values should be scanned next.
AssignmentStatus check_shape(const CostMatrixView& cost, const int* row_to_col, int max_rows, int max_cols) {
  if (cost.rows < 0 || cost.cols < 0) return AssignmentStatus::InvalidCost;
  if (cost.rows > max_rows || cost.cols > max_cols) return AssignmentStatus::TooLarge;
  if (cost.rows > 0 && row_to_col == nullptr) return AssignmentStatus::InvalidCost;
  if (cost.rows > 0 && cost.cols > 0 && cost.data == nullptr) return AssignmentStatus::InvalidCost;
  return AssignmentStatus::Ok;
}

// NaN has no order and -inf would make every assignment through it "optimal"; +inf (kForbidden)
// and any finite value are fine. `c > -inf` is false exactly for NaN and -inf. The check runs on
// every solve, so it is one branch-free select per entry; the flag is a double because GCC
// vectorizes that select but not a bool or int flag fed by double comparisons.
bool costs_valid(const CostMatrixView& cost) {
  constexpr double kMinusInf = -std::numeric_limits<double>::infinity();
  const std::size_t count = to_size(cost.rows) * to_size(cost.cols);
  double invalid = 0.0;
  for (std::size_t k = 0; k < count; ++k) invalid = cost.data[k] > kMinusInf ? invalid : 1.0;
  return invalid == 0.0;
}

// The square-augmented rows x (cols + rows) matrix of a gated problem: row i's costs, then one
// dummy column per row, row i's own (cols + i) at `gate` and the others forbidden.
void write_augmented(const double* cost, int rows, int cols, double gate, double* out) {
  const int aug_cols = cols + rows;
  for (int i = 0; i < rows; ++i) {
    double* row = out + static_cast<std::size_t>(i) * to_size(aug_cols);
    std::copy(cost + static_cast<std::size_t>(i) * to_size(cols),
              cost + static_cast<std::size_t>(i + 1) * to_size(cols), row);
    std::fill(row + cols, row + aug_cols, kForbidden);
    row[cols + i] = gate;
  }
}

}  // namespace

LinearAssignment::LinearAssignment(int max_rows, int max_cols)
    : max_rows_(std::max(max_rows, 0)), max_cols_(std::max(max_cols, 0)) {
  // Inner problems (rows <= cols) have at most max_rows rows: a transposed problem has
  // cols < rows <= max_rows rows, a gated one keeps its rows. They have at most max_cols + max_rows
  // columns: the gated problem appends one dummy column per row.
  const std::size_t inner_rows = to_size(max_rows_);
  const std::size_t inner_cols = to_size(max_cols_) + to_size(max_rows_);
  transposed_.assign(inner_rows * inner_cols, 0.0);
  tmp_row_to_col_.assign(inner_rows, -1);

  u_.assign(inner_rows, 0.0);
  col4row_.assign(inner_rows, -1);
  v_.assign(inner_cols, 0.0);
  shortest_.assign(inner_cols, 0.0);
  path_.assign(inner_cols, -1);
  row4col_.assign(inner_cols, -1);
  remaining_.assign(inner_cols, 0);
  free_rows_.assign(inner_rows, 0);
  rooted_.assign(inner_rows, 0);

  hungarian_matrix_.assign(inner_rows * inner_cols, 0.0);
  star_col_of_row_.assign(inner_rows, -1);
  prime_col_of_row_.assign(inner_rows, -1);
  row_covered_.assign(inner_rows, 0);
  star_row_of_col_.assign(inner_cols, -1);
  col_covered_.assign(inner_cols, 0);
  // An alternating path starts at a prime and alternates star/prime: at most 2 * rows + 1 zeros.
  path_rows_.assign(2 * inner_rows + 1, -1);
  path_cols_.assign(2 * inner_rows + 1, -1);
}

AssignmentStatus LinearAssignment::solve(const CostMatrixView& cost, int* row_to_col,
                                         AssignmentMethod method) {
  const AssignmentStatus shape = check_shape(cost, row_to_col, max_rows_, max_cols_);
  fill_unassigned(row_to_col, cost.rows);
  if (shape != AssignmentStatus::Ok) return shape;
  const int rows = cost.rows;
  const int cols = cost.cols;
  if (rows == 0 || cols == 0) return AssignmentStatus::Ok;
  if (!costs_valid(cost)) return AssignmentStatus::InvalidCost;

  const auto run = [&](const double* data, int r, int c, int* out) {
    return method == AssignmentMethod::Hungarian ? solve_hungarian(data, r, c, out)
                                                 : solve_jv(data, r, c, out);
  };

  if (rows <= cols) {
    const AssignmentStatus status = run(cost.data, rows, cols, row_to_col);
    if (status != AssignmentStatus::Ok) fill_unassigned(row_to_col, rows);
    return status;
  }

  // More observations than landmarks: every column gets a row. Both algorithms need rows <= cols,
  // so solve the transposed problem and invert its answer.
  double* transposed = transposed_.data();
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) transposed[j * rows + i] = cost.data[i * cols + j];
  }
  int* col_to_row = tmp_row_to_col_.data();
  const AssignmentStatus status = run(transposed, cols, rows, col_to_row);
  if (status != AssignmentStatus::Ok) return status;
  for (int j = 0; j < cols; ++j) row_to_col[col_to_row[j]] = j;
  return AssignmentStatus::Ok;
}

AssignmentStatus LinearAssignment::solve_gated(const CostMatrixView& cost, double gate, int* row_to_col,
                                               AssignmentMethod method) {
  if (!(gate > 0.0) || !std::isfinite(gate)) return solve(cost, row_to_col, method);

  const AssignmentStatus shape = check_shape(cost, row_to_col, max_rows_, max_cols_);
  fill_unassigned(row_to_col, cost.rows);
  if (shape != AssignmentStatus::Ok) return shape;
  const int rows = cost.rows;
  const int cols = cost.cols;
  if (rows == 0 || cols == 0) return AssignmentStatus::Ok;  // nothing to match: every row pays the gate
  if (!costs_valid(cost)) return AssignmentStatus::InvalidCost;

  // Square-augmented problem: rows x (cols + rows), where dummy column cols + k is row k's private
  // "unmatched" option at cost `gate`. Every row has a finite dummy, so the problem is always
  // feasible, and rows <= cols + rows means no transposition is needed.
  const int aug_cols = cols + rows;
  double* augmented = transposed_.data();
  write_augmented(cost.data, rows, cols, gate, augmented);
  int* inner = tmp_row_to_col_.data();
  const AssignmentStatus status = method == AssignmentMethod::Hungarian
                                      ? solve_hungarian(augmented, rows, aug_cols, inner)
                                      : solve_jv(augmented, rows, aug_cols, inner);
  if (status != AssignmentStatus::Ok) return status;
  for (int i = 0; i < rows; ++i) row_to_col[i] = inner[i] < cols ? inner[i] : -1;
  return AssignmentStatus::Ok;
}

AssignmentStatus LinearAssignment::solve_squared(double* squared, int rows, int cols, double gate,
                                                 int* row_to_col) {
  const CostMatrixView view{squared, rows, cols};
  const AssignmentStatus shape = check_shape(view, row_to_col, max_rows_, max_cols_);
  if (shape != AssignmentStatus::Ok || rows == 0 || cols == 0) {
    fill_unassigned(row_to_col, rows);
    return shape;
  }
  const bool gated = gate > 0.0 && std::isfinite(gate);
  if (!gated && rows > cols) {
    // Every column gets a row, and which rows go unmatched depends on all of them: root everything
    // and let solve() transpose (NaN forbidden, as solve_jv_squared treats it).
    const std::size_t count = to_size(rows) * to_size(cols);
    for (std::size_t k = 0; k < count; ++k) {
      if (squared[k] < 0.0) {
        fill_unassigned(row_to_col, rows);
        return AssignmentStatus::InvalidCost;
      }
      squared[k] = std::isnan(squared[k]) ? kForbidden : std::sqrt(squared[k]);
    }
    return solve(view, row_to_col, AssignmentMethod::JonkerVolgenantCrouse);
  }
  AssignmentStatus status = AssignmentStatus::Ok;
  if (!gated) {
    status = solve_jv_squared(squared, rows, cols, cols, row_to_col);
  } else {
    // The square-augmented problem of solve_gated, its dummy columns holding final costs.
    const int aug_cols = cols + rows;
    double* augmented = transposed_.data();
    write_augmented(squared, rows, cols, gate, augmented);
    int* inner = tmp_row_to_col_.data();
    status = solve_jv_squared(augmented, rows, aug_cols, cols, inner);
    if (status == AssignmentStatus::Ok)
      for (int i = 0; i < rows; ++i) row_to_col[i] = inner[i] < cols ? inner[i] : -1;
  }
  if (status != AssignmentStatus::Ok) fill_unassigned(row_to_col, rows);
  return status;
}

double assignment_cost(const CostMatrixView& cost, const int* row_to_col, double unassigned_cost) {
  double total = 0.0;
  for (int i = 0; i < cost.rows; ++i) {
    const int j = row_to_col[i];
    total += (j >= 0 && j < cost.cols) ? cost(i, j) : unassigned_cost;
  }
  return total;
}

}  // namespace ilm
