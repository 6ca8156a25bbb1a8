// Property tests of the linear assignment solver (paper, "Data Association") against exhaustive
// search, for both methods, every shape from 1x1 to 8x8, ties, forbidden pairs and gating.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "allocation_counter.hpp"
#include "ilm/core/assignment/assignment.hpp"

namespace ilm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTolerance = 1e-9;

struct Problem {
  int rows = 0;
  int cols = 0;
  std::vector<double> cost;
  CostMatrixView view() const { return {cost.data(), rows, cols}; }
};

// Exhaustive search over injective maps. Plain: every element of the smaller side is matched to a
// distinct element of the larger side. Gated: every row takes a distinct column or pays `gate`.
class ExhaustiveOracle {
 public:
  explicit ExhaustiveOracle(const CostMatrixView& cost) : cost_(cost) {}

  double min_cost() {
    by_rows_ = cost_.rows <= cost_.cols;
    used_.assign(static_cast<std::size_t>(by_rows_ ? cost_.cols : cost_.rows), 0);
    best_ = kInf;
    search_plain(0, 0.0);
    return best_;
  }

  double min_gated_cost(double gate) {
    gate_ = gate;
    used_.assign(static_cast<std::size_t>(cost_.cols), 0);
    best_ = kInf;
    search_gated(0, 0.0);
    return best_;
  }

 private:
  void search_plain(int depth, double total) {
    const int smaller = by_rows_ ? cost_.rows : cost_.cols;
    if (depth == smaller) {
      best_ = std::min(best_, total);
      return;
    }
    for (std::size_t other = 0; other < used_.size(); ++other) {
      const int k = static_cast<int>(other);
      const double c = by_rows_ ? cost_(depth, k) : cost_(k, depth);
      if (used_[other] || c == kInf) continue;
      used_[other] = 1;
      search_plain(depth + 1, total + c);
      used_[other] = 0;
    }
  }

  void search_gated(int row, double total) {
    if (row == cost_.rows) {
      best_ = std::min(best_, total);
      return;
    }
    search_gated(row + 1, total + gate_);
    for (int j = 0; j < cost_.cols; ++j) {
      const auto index = static_cast<std::size_t>(j);
      if (used_[index] || cost_(row, j) == kInf) continue;
      used_[index] = 1;
      search_gated(row + 1, total + cost_(row, j));
      used_[index] = 0;
    }
  }

  CostMatrixView cost_;
  bool by_rows_ = true;
  double gate_ = 0.0;
  double best_ = kInf;
  std::vector<char> used_;
};

// Integer costs in [0, 4] (many ties), integers in [-3, 6] (negative costs) or reals in [0, 10],
// with a forbidden-pair probability from 0 to 0.9 so that many instances are infeasible.
Problem random_problem(std::mt19937& rng, int rows, int cols) {
  static constexpr double kForbiddenProbability[] = {0.0, 0.15, 0.4, 0.7, 0.9};
  const int kind = std::uniform_int_distribution<int>(0, 2)(rng);
  const double p_forbidden = kForbiddenProbability[std::uniform_int_distribution<int>(0, 4)(rng)];
  std::uniform_int_distribution<int> small(0, 4);
  std::uniform_int_distribution<int> signed_small(-3, 6);
  std::uniform_real_distribution<double> real(0.0, 10.0);
  std::bernoulli_distribution forbidden(p_forbidden);
  Problem p{rows, cols, std::vector<double>(static_cast<std::size_t>(rows * cols))};
  for (double& c : p.cost) {
    c = kind == 0 ? small(rng) : kind == 1 ? signed_small(rng) : real(rng);
    if (forbidden(rng)) c = kForbidden;
  }
  return p;
}

// One-to-one, in range, no forbidden pair; `expected_matches` assigned rows unless negative.
void expect_valid(const Problem& p, const std::vector<int>& row_to_col, int expected_matches) {
  std::vector<char> col_used(static_cast<std::size_t>(p.cols), 0);
  int matches = 0;
  for (int i = 0; i < p.rows; ++i) {
    const int j = row_to_col[static_cast<std::size_t>(i)];
    if (j == -1) continue;
    ASSERT_GE(j, 0);
    ASSERT_LT(j, p.cols);
    EXPECT_FALSE(col_used[static_cast<std::size_t>(j)]) << "column " << j << " assigned twice";
    col_used[static_cast<std::size_t>(j)] = 1;
    EXPECT_NE(p.view()(i, j), kForbidden) << "forbidden pair (" << i << ", " << j << ") used";
    ++matches;
  }
  if (expected_matches >= 0) {
    EXPECT_EQ(matches, expected_matches);
  }
}

// A plain (ungated) answer against the oracle's optimum `best`: Infeasible with every row
// unassigned when there is none, otherwise Ok, one-to-one, allowed pairs only, and optimal.
// Returns whether the problem was feasible.
bool check_plain_answer(const Problem& p, AssignmentStatus status, const std::vector<int>& row_to_col,
                        double best) {
  if (best == kInf) {
    EXPECT_EQ(status, AssignmentStatus::Infeasible);
    for (int j : row_to_col) EXPECT_EQ(j, -1);
    return false;
  }
  EXPECT_EQ(status, AssignmentStatus::Ok);
  if (status != AssignmentStatus::Ok) return true;
  expect_valid(p, row_to_col, std::min(p.rows, p.cols));
  EXPECT_NEAR(assignment_cost(p.view(), row_to_col.data()), best, kTolerance);
  return true;
}

std::string method_name(AssignmentMethod method) {
  return method == AssignmentMethod::Hungarian ? "Hungarian" : "JonkerVolgenant";
}

using ShapeAndMethod = std::tuple<int, int, AssignmentMethod>;

std::string shape_and_method_name(const ::testing::TestParamInfo<ShapeAndMethod>& param_info) {
  const auto [rows, cols, method] = param_info.param;
  return method_name(method) + "_" + std::to_string(rows) + "x" + std::to_string(cols);
}

std::string method_test_name(const ::testing::TestParamInfo<AssignmentMethod>& param_info) {
  return method_name(param_info.param);
}

class AssignmentVsOracle : public ::testing::TestWithParam<ShapeAndMethod> {};

TEST_P(AssignmentVsOracle, OptimalFeasibleAndOneToOne) {
  const auto [rows, cols, method] = GetParam();
  std::mt19937 rng(static_cast<unsigned>(1000 + 10 * rows + cols));
  LinearAssignment solver(8, 8);
  int feasible = 0;
  int infeasible = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Problem p = random_problem(rng, rows, cols);
    const double oracle = ExhaustiveOracle(p.view()).min_cost();
    std::vector<int> row_to_col(static_cast<std::size_t>(rows), 7);
    const AssignmentStatus status = solver.solve(p.view(), row_to_col.data(), method);
    SCOPED_TRACE("trial " + std::to_string(trial));
    ++(check_plain_answer(p, status, row_to_col, oracle) ? feasible : infeasible);
  }
  EXPECT_GT(feasible, 0);
  EXPECT_GT(infeasible, 0);
}

TEST_P(AssignmentVsOracle, GatedOptimalAndOneToOne) {
  const auto [rows, cols, method] = GetParam();
  std::mt19937 rng(static_cast<unsigned>(2000 + 10 * rows + cols));
  LinearAssignment solver(8, 8);
  // Gates on and between the integer cost values, so "match" and "stay unmatched" often tie.
  static constexpr double kGates[] = {0.5, 1.0, 2.0, 3.5, 6.0};
  int unmatched = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const Problem p = random_problem(rng, rows, cols);
    const double gate = kGates[trial % 5];
    const double oracle = ExhaustiveOracle(p.view()).min_gated_cost(gate);
    std::vector<int> row_to_col(static_cast<std::size_t>(rows), 7);
    SCOPED_TRACE("trial " + std::to_string(trial) + ", gate " + std::to_string(gate));
    ASSERT_EQ(solver.solve_gated(p.view(), gate, row_to_col.data(), method), AssignmentStatus::Ok);
    expect_valid(p, row_to_col, -1);
    EXPECT_NEAR(assignment_cost(p.view(), row_to_col.data(), gate), oracle, kTolerance);
    for (int j : row_to_col) unmatched += j == -1 ? 1 : 0;
  }
  EXPECT_GT(unmatched, 0);
}

INSTANTIATE_TEST_SUITE_P(AllShapes, AssignmentVsOracle,
                         ::testing::Combine(::testing::Range(1, 9), ::testing::Range(1, 9),
                                            ::testing::Values(AssignmentMethod::JonkerVolgenantCrouse,
                                                              AssignmentMethod::Hungarian)),
                         shape_and_method_name);

// solve_squared against the oracle on the roots: the problems of random_problem without the
// negative kind, given as squares (integer costs keep their ties: sqrt(k * k) == k exactly).
class SquaredCostsVsOracle : public ::testing::TestWithParam<std::tuple<int, int>> {};

std::string shape_name(const ::testing::TestParamInfo<std::tuple<int, int>>& param_info) {
  return std::to_string(std::get<0>(param_info.param)) + "x" + std::to_string(std::get<1>(param_info.param));
}

Problem non_negative_problem(std::mt19937& rng, int rows, int cols) {
  for (;;) {
    Problem p = random_problem(rng, rows, cols);
    if (std::all_of(p.cost.begin(), p.cost.end(), [](double c) { return c >= 0.0; })) return p;
  }
}

std::vector<double> squares_of(const Problem& p) {
  std::vector<double> squared(p.cost.size());
  std::transform(p.cost.begin(), p.cost.end(), squared.begin(), [](double c) { return c * c; });
  return squared;
}

TEST_P(SquaredCostsVsOracle, OptimalOnTheRootsPlainAndGated) {
  const auto [rows, cols] = GetParam();
  std::mt19937 rng(static_cast<unsigned>(3000 + 10 * rows + cols));
  LinearAssignment solver(8, 8);
  static constexpr double kGates[] = {0.0, 0.5, 1.0, 2.0, 3.5, 6.0};
  int feasible = 0, unmatched = 0;
  for (int trial = 0; trial < 240; ++trial) {
    const Problem p = non_negative_problem(rng, rows, cols);
    const double gate = kGates[trial % 6];
    std::vector<double> squared = squares_of(p);
    std::vector<int> row_to_col(static_cast<std::size_t>(rows), 7);
    SCOPED_TRACE("trial " + std::to_string(trial) + ", gate " + std::to_string(gate));
    const AssignmentStatus status = solver.solve_squared(squared.data(), rows, cols, gate, row_to_col.data());
    ExhaustiveOracle oracle(p.view());
    if (gate > 0.0) {
      ASSERT_EQ(status, AssignmentStatus::Ok);
      expect_valid(p, row_to_col, -1);
      EXPECT_NEAR(assignment_cost(p.view(), row_to_col.data(), gate), oracle.min_gated_cost(gate),
                  kTolerance);
      for (int j : row_to_col) unmatched += j == -1 ? 1 : 0;
      continue;
    }
    feasible += check_plain_answer(p, status, row_to_col, oracle.min_cost()) ? 1 : 0;
  }
  EXPECT_GT(feasible, 0);
  EXPECT_GT(unmatched, 0);
}

INSTANTIATE_TEST_SUITE_P(AllShapes, SquaredCostsVsOracle,
                         ::testing::Combine(::testing::Range(1, 9), ::testing::Range(1, 9)), shape_name);

// complete() against the oracle: a random subset of the rows starts on its cheapest column (the
// first, when no earlier starting row has it), the rest are completed. Rows <= cols, as it
// requires. It must ask for the costs only of rows it visits, each at most once per search.
class CompletionVsOracle : public ::testing::TestWithParam<std::tuple<int, int>> {};

struct CountingRows {
  const Problem* problem;
  std::vector<int> asked;
  static const double* row(void* self, int i) {
    auto& c = *static_cast<CountingRows*>(self);
    ++c.asked[static_cast<std::size_t>(i)];
    return c.problem->cost.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(c.problem->cols);
  }
};

TEST_P(CompletionVsOracle, OptimalFromADualFeasibleStart) {
  const auto [rows, cols] = GetParam();
  std::mt19937 rng(static_cast<unsigned>(5000 + 10 * rows + cols));
  std::bernoulli_distribution starts(0.6);
  LinearAssignment solver(8, 8);
  int feasible = 0, with_free_rows = 0;
  for (int trial = 0; trial < 240; ++trial) {
    const Problem p = non_negative_problem(rng, rows, cols);
    std::vector<int> start(static_cast<std::size_t>(rows), -1);
    std::vector<double> start_cost(static_cast<std::size_t>(rows), 0.0);
    std::vector<char> taken(static_cast<std::size_t>(cols), 0);
    for (int i = 0; i < rows; ++i) {
      const double* row = p.cost.data() + static_cast<std::size_t>(i * cols);
      const int cheapest = static_cast<int>(std::min_element(row, row + cols) - row);
      if (row[cheapest] == kForbidden || taken[static_cast<std::size_t>(cheapest)] || !starts(rng)) continue;
      taken[static_cast<std::size_t>(cheapest)] = 1;
      start[static_cast<std::size_t>(i)] = cheapest;
      start_cost[static_cast<std::size_t>(i)] = row[cheapest];
    }
    const bool any_free = std::count(start.begin(), start.end(), -1) > 0;
    with_free_rows += any_free ? 1 : 0;
    CountingRows counter{&p, std::vector<int>(static_cast<std::size_t>(rows), 0)};
    std::vector<int> row_to_col(static_cast<std::size_t>(rows), 7);
    SCOPED_TRACE("trial " + std::to_string(trial));
    const AssignmentStatus status = solver.complete(rows, cols, start.data(), start_cost.data(),
                                                    &CountingRows::row, &counter, row_to_col.data());
    if (!any_free) {
      ASSERT_EQ(status, AssignmentStatus::Ok);
      EXPECT_EQ(row_to_col, start);
      EXPECT_EQ(std::count(counter.asked.begin(), counter.asked.end(), 0), rows) << "no search, no costs";
      continue;
    }
    const double oracle = ExhaustiveOracle(p.view()).min_cost();
    if (oracle == kInf) {
      EXPECT_EQ(status, AssignmentStatus::Infeasible);
      continue;
    }
    ASSERT_EQ(status, AssignmentStatus::Ok);
    expect_valid(p, row_to_col, rows);
    EXPECT_NEAR(assignment_cost(p.view(), row_to_col.data(), 0.0), oracle, kTolerance);
    ++feasible;
  }
  EXPECT_GT(feasible, 0);
  EXPECT_GT(with_free_rows, 0);
}

std::vector<std::tuple<int, int>> shapes_with_rows_at_most_cols() {
  std::vector<std::tuple<int, int>> shapes;
  for (int rows = 1; rows <= 8; ++rows)
    for (int cols = rows; cols <= 8; ++cols) shapes.emplace_back(rows, cols);
  return shapes;
}

INSTANTIATE_TEST_SUITE_P(AllShapes, CompletionVsOracle, ::testing::ValuesIn(shapes_with_rows_at_most_cols()),
                         shape_name);

TEST(Completion, BadStartsAndShapesAreErrors) {
  LinearAssignment solver(3, 4);
  const Problem p{3, 4, std::vector<double>(12, 1.0)};
  CountingRows counter{&p, std::vector<int>(3, 0)};
  std::vector<int> row_to_col(3, 7);
  const std::vector<double> cost(3, 1.0);
  const auto complete = [&](int rows, int cols, std::vector<int> start) {
    return solver.complete(rows, cols, start.data(), cost.data(), &CountingRows::row, &counter,
                           row_to_col.data());
  };
  EXPECT_EQ(complete(3, 4, {0, 0, -1}), AssignmentStatus::InvalidCost) << "two rows on one column";
  EXPECT_EQ(complete(3, 4, {4, -1, -1}), AssignmentStatus::InvalidCost) << "column out of range";
  EXPECT_EQ(complete(3, 2, {-1, -1, -1}), AssignmentStatus::Infeasible) << "more rows than columns";
  EXPECT_EQ(complete(3, 5, {-1, -1, -1}), AssignmentStatus::TooLarge);
  EXPECT_EQ(row_to_col, (std::vector<int>{7, 7, 7})) << "written only on Ok";
  const std::vector<double> negative = {-1.0, 1.0, 1.0};
  std::vector<int> start = {0, -1, -1};
  EXPECT_EQ(
      solver.complete(3, 4, start.data(), negative.data(), &CountingRows::row, &counter, row_to_col.data()),
      AssignmentStatus::InvalidCost);
  EXPECT_EQ(complete(3, 4, {2, -1, -1}), AssignmentStatus::Ok);
  EXPECT_EQ(row_to_col[0], 2) << "all costs equal: the start is optimal and kept";
}

TEST(SquaredCosts, ObservationsNearDistinctLandmarksTakeThemAndConflictsAreResolved) {
  // Squared distances of three observations to four landmarks: rows 0 and 2 both have landmark 1
  // nearest (1 and 0.25); the optimum gives it to row 2 and row 0 its second choice (4):
  // 2 + 1 + 0.5 = 3.5 against 1 + 1 + 3 = 5 with row 0 keeping landmark 1.
  std::vector<double> squared = {9.0,  1.0,  4.0, 25.0,  //
                                 1.0,  16.0, 9.0, 9.0,   //
                                 16.0, 0.25, 9.0, 16.0};
  LinearAssignment solver(3, 4);
  std::vector<int> row_to_col(3);
  ASSERT_EQ(solver.solve_squared(squared.data(), 3, 4, 0.0, row_to_col.data()), AssignmentStatus::Ok);
  EXPECT_EQ(row_to_col, (std::vector<int>{2, 0, 1}));
}

TEST(SquaredCosts, NegativeIsInvalidAndNanIsForbidden) {
  LinearAssignment solver(3, 3);
  std::vector<int> row_to_col(3, 7);
  for (int rows : {2, 3}) {
    std::vector<double> negative = {1.0, 4.0, 9.0, 16.0, -1.0, 36.0, 4.0, 1.0, 9.0};
    EXPECT_EQ(solver.solve_squared(negative.data(), rows, 3, 0.0, row_to_col.data()),
              AssignmentStatus::InvalidCost);
    EXPECT_EQ(row_to_col[0], -1);
  }
  // Transposed path too: 3 rows, 2 columns.
  std::vector<double> negative_tall = {1.0, 4.0, -9.0, 16.0, 1.0, 4.0};
  EXPECT_EQ(solver.solve_squared(negative_tall.data(), 3, 2, 0.0, row_to_col.data()),
            AssignmentStatus::InvalidCost);
  // NaN where the cheapest plan would be: the answer is the one with that pair forbidden.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int rows : {2, 3}) {
    std::vector<double> with_nan = {nan, 4.0, 9.0, 1.0, 16.0, 36.0, 9.0, 9.0, 1.0};
    std::vector<double> with_forbidden = {kForbidden, 2.0, 3.0, 1.0, 4.0, 6.0, 3.0, 3.0, 1.0};
    std::vector<int> expected(3);
    ASSERT_EQ(solver.solve({with_forbidden.data(), rows, 3}, expected.data()), AssignmentStatus::Ok);
    ASSERT_EQ(solver.solve_squared(with_nan.data(), rows, 3, 0.0, row_to_col.data()), AssignmentStatus::Ok);
    for (int i = 0; i < rows; ++i) EXPECT_EQ(row_to_col[i], expected[i]) << rows << " rows, row " << i;
  }
}

class AssignmentCases : public ::testing::TestWithParam<AssignmentMethod> {};

TEST_P(AssignmentCases, EmptyProblemsAreOkAndUnassigned) {
  LinearAssignment solver(5, 5);
  std::vector<int> row_to_col(5, 3);
  EXPECT_EQ(solver.solve({nullptr, 0, 0}, row_to_col.data(), GetParam()), AssignmentStatus::Ok);
  EXPECT_EQ(solver.solve({nullptr, 0, 5}, row_to_col.data(), GetParam()), AssignmentStatus::Ok);
  EXPECT_EQ(solver.solve({nullptr, 5, 0}, row_to_col.data(), GetParam()), AssignmentStatus::Ok);
  EXPECT_EQ(row_to_col, std::vector<int>(5, -1));
  row_to_col.assign(5, 3);
  EXPECT_EQ(solver.solve_gated({nullptr, 5, 0}, 1.0, row_to_col.data(), GetParam()), AssignmentStatus::Ok);
  EXPECT_EQ(row_to_col, std::vector<int>(5, -1));
}

TEST_P(AssignmentCases, OneByOne) {
  LinearAssignment solver(1, 1);
  int col = 5;
  const double allowed = 3.5;
  EXPECT_EQ(solver.solve({&allowed, 1, 1}, &col, GetParam()), AssignmentStatus::Ok);
  EXPECT_EQ(col, 0);
  EXPECT_EQ(solver.solve_gated({&allowed, 1, 1}, 2.0, &col, GetParam()), AssignmentStatus::Ok);
  EXPECT_EQ(col, -1);
  EXPECT_EQ(solver.solve_gated({&allowed, 1, 1}, 4.0, &col, GetParam()), AssignmentStatus::Ok);
  EXPECT_EQ(col, 0);
  const double forbidden = kForbidden;
  EXPECT_EQ(solver.solve({&forbidden, 1, 1}, &col, GetParam()), AssignmentStatus::Infeasible);
  EXPECT_EQ(col, -1);
}

TEST_P(AssignmentCases, NanOrMinusInfinityIsInvalidCost) {
  LinearAssignment solver(3, 3);
  std::vector<int> row_to_col(3);
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), -kInf}) {
    const std::vector<double> cost = {1.0, 2.0, 3.0, 4.0, bad, 6.0};
    EXPECT_EQ(solver.solve({cost.data(), 2, 3}, row_to_col.data(), GetParam()),
              AssignmentStatus::InvalidCost);
    EXPECT_EQ(solver.solve({cost.data(), 3, 2}, row_to_col.data(), GetParam()),
              AssignmentStatus::InvalidCost);
    EXPECT_EQ(solver.solve_gated({cost.data(), 2, 3}, 1.0, row_to_col.data(), GetParam()),
              AssignmentStatus::InvalidCost);
  }
}

TEST_P(AssignmentCases, AboveCapacityIsTooLarge) {
  LinearAssignment solver(4, 6);
  const std::vector<double> cost(7 * 7, 1.0);
  std::vector<int> row_to_col(7);
  EXPECT_EQ(solver.solve({cost.data(), 5, 3}, row_to_col.data(), GetParam()), AssignmentStatus::TooLarge);
  EXPECT_EQ(solver.solve({cost.data(), 3, 7}, row_to_col.data(), GetParam()), AssignmentStatus::TooLarge);
  EXPECT_EQ(solver.solve_gated({cost.data(), 5, 6}, 1.0, row_to_col.data(), GetParam()),
            AssignmentStatus::TooLarge);
  EXPECT_EQ(solver.solve({cost.data(), 4, 6}, row_to_col.data(), GetParam()), AssignmentStatus::Ok);
}

TEST_P(AssignmentCases, HandCheckedThreeByThree) {
  // Row 1 wants column 1 (cost 0), but then row 0 pays 3 or 4; the optimum gives column 1 to
  // row 0 and column 0 to row 1: 1 + 2 + 2 = 5 (the other five permutations cost 6 to 11).
  const std::vector<double> cost = {4, 1, 3,  //
                                    2, 0, 5,  //
                                    3, 2, 2};
  LinearAssignment solver(3, 3);
  std::vector<int> row_to_col(3);
  ASSERT_EQ(solver.solve({cost.data(), 3, 3}, row_to_col.data(), GetParam()), AssignmentStatus::Ok);
  EXPECT_EQ(row_to_col, (std::vector<int>{1, 0, 2}));
  EXPECT_DOUBLE_EQ(assignment_cost({cost.data(), 3, 3}, row_to_col.data()), 5.0);
}

TEST_P(AssignmentCases, GateLeavesFarObservationUnmatchedInsteadOfStealingAMatch) {
  // Observation 0 is 0.1 m from landmark A. Observation 1 is a false positive 2 m from A and 5 m
  // from B. Forced one-to-one, the cheapest plan moves observation 0 to B (3 + 2 < 0.1 + 5); with
  // a 1.5 m gate the false positive stays unmatched and observation 0 keeps A.
  const std::vector<double> cost = {0.1, 3.0,  //
                                    2.0, 5.0};
  LinearAssignment solver(2, 2);
  std::vector<int> row_to_col(2);
  ASSERT_EQ(solver.solve({cost.data(), 2, 2}, row_to_col.data(), GetParam()), AssignmentStatus::Ok);
  EXPECT_EQ(row_to_col, (std::vector<int>{1, 0}));
  ASSERT_EQ(solver.solve_gated({cost.data(), 2, 2}, 1.5, row_to_col.data(), GetParam()),
            AssignmentStatus::Ok);
  EXPECT_EQ(row_to_col, (std::vector<int>{0, -1}));
  for (double no_gate : {0.0, -1.0, kInf, std::numeric_limits<double>::quiet_NaN()}) {
    ASSERT_EQ(solver.solve_gated({cost.data(), 2, 2}, no_gate, row_to_col.data(), GetParam()),
              AssignmentStatus::Ok);
    EXPECT_EQ(row_to_col, (std::vector<int>{1, 0})) << "gate " << no_gate << " must mean no gating";
  }
}

TEST_P(AssignmentCases, EveryShapeWithinCapacitySolvesWithoutAllocating) {
  // Unequal capacities catch scratch sized for the wrong side: transposed and gated shapes included.
  for (const auto& [max_rows, max_cols] : {std::pair{12, 31}, std::pair{31, 12}}) {
    LinearAssignment solver(max_rows, max_cols);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> distance(0.0, 10.0);
    std::vector<double> cost(static_cast<std::size_t>(max_rows * max_cols));
    for (double& c : cost) c = distance(rng);
    std::vector<int> row_to_col(static_cast<std::size_t>(max_rows));
    std::vector<double> squared(cost.size());  // solve_squared roots its input in place
    const long before = test::allocation_count;
    for (int rows = 1; rows <= max_rows; ++rows) {
      for (int cols = 1; cols <= max_cols; ++cols) {
        const CostMatrixView view{cost.data(), rows, cols};
        ASSERT_EQ(solver.solve(view, row_to_col.data(), GetParam()), AssignmentStatus::Ok);
        ASSERT_EQ(solver.solve_gated(view, 2.0, row_to_col.data(), GetParam()), AssignmentStatus::Ok);
        std::copy(cost.begin(), cost.begin() + rows * cols, squared.begin());
        ASSERT_EQ(solver.solve_squared(squared.data(), rows, cols, 0.0, row_to_col.data()),
                  AssignmentStatus::Ok);
        std::copy(cost.begin(), cost.begin() + rows * cols, squared.begin());
        ASSERT_EQ(solver.solve_squared(squared.data(), rows, cols, 2.0, row_to_col.data()),
                  AssignmentStatus::Ok);
      }
    }
    EXPECT_EQ(test::allocation_count, before) << "capacity " << max_rows << "x" << max_cols;
  }
}

INSTANTIATE_TEST_SUITE_P(BothMethods, AssignmentCases,
                         ::testing::Values(AssignmentMethod::JonkerVolgenantCrouse,
                                           AssignmentMethod::Hungarian),
                         method_test_name);

}  // namespace
}  // namespace ilm
