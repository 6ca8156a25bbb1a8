#pragma once
// Optimal rectangular linear assignment (paper, "Data Association"): match n observations to m
// map landmarks minimizing the summed cost, one-to-one.

#include <limits>
#include <vector>

namespace ilm {

/// Cost of a forbidden pair (for example an observation and a landmark of another type).
inline constexpr double kForbidden = std::numeric_limits<double>::infinity();

enum class AssignmentStatus {
  Ok,           ///< optimal assignment found
  Infeasible,   ///< forbidden pairs leave no assignment of every row (or column, when cols < rows)
  InvalidCost,  ///< a cost is NaN or -inf
  TooLarge,     ///< rows or cols exceed the capacity given at construction
};

/// Read-only row-major cost matrix: cost(i, j) = data[i * cols + j]. kForbidden marks forbidden pairs.
struct CostMatrixView {
  const double* data = nullptr;
  int rows = 0;
  int cols = 0;
  double operator()(int i, int j) const { return data[i * cols + j]; }
};

/// Which algorithm LinearAssignment::solve runs.
enum class AssignmentMethod {
  JonkerVolgenantCrouse,  ///< shortest augmenting path JV for rectangular problems (Crouse 2016)
  Hungarian,              ///< Kuhn-Munkres with stars, primes and covers (Munkres 1957)
};

/// Solves rectangular assignment problems without heap allocation once constructed: all
/// scratch memory is sized for (max_rows, max_cols) up front, so it is safe on the per-frame path.
///
/// Semantics of solve(): every row is assigned to a distinct column when rows <= cols, every
/// column to a distinct row otherwise; the total cost is minimal. row_to_col[i] is the column of
/// row i or -1 (only possible when rows > cols). Ties may be broken either way.
///
/// Gating (`gate` > 0): a row may also stay unassigned at cost `gate`, so a row whose best
/// available match costs more than `gate` stays unmatched instead of being forced onto a wrong
/// column; the minimized objective is sum over rows of (assigned ? cost : gate). This is solved as
/// the square-augmented problem with one private dummy column per row.
class LinearAssignment {
 public:
  LinearAssignment(int max_rows, int max_cols);

  AssignmentStatus solve(const CostMatrixView& cost, int* row_to_col,
                         AssignmentMethod method = AssignmentMethod::JonkerVolgenantCrouse);
  AssignmentStatus solve_gated(const CostMatrixView& cost, double gate, int* row_to_col,
                               AssignmentMethod method = AssignmentMethod::JonkerVolgenantCrouse);

  /// The same problem (JV) with the costs given as squares: the cost of (i, j) is
  /// sqrt(squared[i * cols + j]), a Euclidean distance given as its squared distance, as the
  /// association has them (the paper's C_ij). `gate` as in solve_gated, <= 0 for none. A negative
  /// entry is InvalidCost; +inf (kForbidden) and NaN forbid the pair (there is no separate pass to
  /// tell NaN apart: this runs several times per frame on distances that cannot be NaN).
  ///
  /// `squared` may be overwritten: rows are rooted in place when the search needs them. This is for
  /// problems where most rows' cheapest column is wanted by no other row, as when landmarks are
  /// matched from a good guess: each row first takes its cheapest column unless an earlier row
  /// already did, only the remaining rows are augmented, and only the rows an augmenting search
  /// visits are rooted. The optimum is solve()'s on the roots; ties may break differently.
  AssignmentStatus solve_squared(double* squared, int rows, int cols, double gate, int* row_to_col);

  /// Row i's `cols` costs, for complete(); may compute them when first asked for. The pointer must
  /// stay valid until complete() returns.
  using RowCosts = const double* (*)(void* context, int row);

  /// Completes a partial assignment (JV, rows <= cols, no gate): row i with start_col[i] >= 0
  /// holds that column at cost start_cost[i], which must be one of the row's cheapest (so the
  /// potentials u = start_cost, v = 0 are a dual-feasible start); the rows with -1 are added by
  /// shortest augmenting paths (Crouse 2016). Only the rows a search visits are asked for their
  /// costs, so when few rows are free most costs are never computed. The result is optimal, as
  /// solve()'s, though ties may break differently. Two rows starting on one column, a column out
  /// of range or a negative start cost is InvalidCost; rows > cols is Infeasible (every row is
  /// assigned). row_to_col is written only on Ok.
  AssignmentStatus complete(int rows, int cols, const int* start_col, const double* start_cost,
                            RowCosts costs, void* context, int* row_to_col);

  int max_rows() const { return max_rows_; }
  int max_cols() const { return max_cols_; }

 private:
  // Implementations work on rows <= cols (the caller transposes) and write row_to_col.
  AssignmentStatus solve_jv(const double* cost, int rows, int cols, int* row_to_col);
  // solve_squared when rows <= stride: the first `squared_cols` entries of each row (of `stride`)
  // are squared costs, the rest final costs (the gate's dummy columns).
  AssignmentStatus solve_jv_squared(double* cost, int rows, int stride, int squared_cols, int* row_to_col);
  AssignmentStatus solve_hungarian(const double* cost, int rows, int cols, int* row_to_col);

  int max_rows_;
  int max_cols_;
  // Scratch, sized in the constructor for the largest inner problem the implementations can see:
  // at most max_rows rows and max_rows + max_cols columns (the gated matrix).
  std::vector<double> transposed_;   // cols x rows copy when rows > cols, or the gated matrix
  std::vector<int> tmp_row_to_col_;  // inner solution before it is mapped back
  // Jonker-Volgenant (Crouse 2016). The visited sets SR/SC are kept implicitly: SC is the tail of
  // remaining_ (columns are swapped out of the live prefix), SR is the rows matched to SC plus the
  // row being augmented, so the dual update touches only visited entries.
  std::vector<double> u_, v_, shortest_;
  std::vector<int> path_, col4row_, row4col_, remaining_;
  std::vector<int> free_rows_;  // rows the JV loop augments, in order
  std::vector<char> rooted_;    // solve_squared: row already holds roots
  // Hungarian (Munkres 1957): a row or column holds at most one star and a row at most one prime,
  // so they are stored as indices instead of boolean matrices.
  std::vector<double> hungarian_matrix_;
  std::vector<int> star_col_of_row_, star_row_of_col_, prime_col_of_row_;
  std::vector<char> row_covered_, col_covered_;
  std::vector<int> path_rows_, path_cols_;
};

/// Total cost of an assignment (unassigned rows cost `unassigned_cost`).
double assignment_cost(const CostMatrixView& cost, const int* row_to_col, double unassigned_cost = 0.0);

}  // namespace ilm
