// Linear assignment timings at the sizes the localizer sees (paper, "Data Association"): a few
// observations against the map's landmarks of one type, up to 12 observations against all 31.
// Costs are Euclidean distances between random points on a 14 m x 9 m field. Each benchmark cycles
// through a pool of instances so the figures are not those of one lucky matrix.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "ilm/core/assignment/assignment.hpp"

namespace {

constexpr int kInstances = 64;
constexpr double kFieldLength = 14.0;  ///< [m]
constexpr double kFieldWidth = 9.0;    ///< [m]
constexpr double kGate = 1.0;          ///< [m] cost of leaving an observation unmatched

struct InstancePool {
  int rows;
  int cols;
  std::vector<double> costs;  // kInstances row-major rows x cols matrices, back to back

  ilm::CostMatrixView view(int k) const {
    return {costs.data() + static_cast<std::size_t>(k) * static_cast<std::size_t>(rows * cols), rows, cols};
  }
};

InstancePool make_pool(int rows, int cols) {
  std::mt19937 rng(static_cast<unsigned>(42 + rows * 100 + cols));
  std::uniform_real_distribution<double> x(-kFieldLength / 2, kFieldLength / 2);
  std::uniform_real_distribution<double> y(-kFieldWidth / 2, kFieldWidth / 2);
  InstancePool pool{rows, cols, {}};
  pool.costs.reserve(static_cast<std::size_t>(kInstances * rows * cols));
  std::vector<double> landmark_x(static_cast<std::size_t>(cols));
  std::vector<double> landmark_y(static_cast<std::size_t>(cols));
  for (int k = 0; k < kInstances; ++k) {
    for (std::size_t j = 0; j < landmark_x.size(); ++j) {
      landmark_x[j] = x(rng);
      landmark_y[j] = y(rng);
    }
    for (int i = 0; i < rows; ++i) {
      const double ox = x(rng);
      const double oy = y(rng);
      for (std::size_t j = 0; j < landmark_x.size(); ++j) {
        pool.costs.push_back(std::hypot(ox - landmark_x[j], oy - landmark_y[j]));
      }
    }
  }
  return pool;
}

ilm::AssignmentMethod method_of(const benchmark::State& state) {
  return state.range(2) == 0 ? ilm::AssignmentMethod::JonkerVolgenantCrouse
                             : ilm::AssignmentMethod::Hungarian;
}

// Args: rows, cols, method (0 = Jonker-Volgenant/Crouse, 1 = Hungarian).
void BM_Assignment(benchmark::State& state) {
  const InstancePool pool = make_pool(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  ilm::LinearAssignment solver(pool.rows, pool.cols);
  const ilm::AssignmentMethod method = method_of(state);
  std::vector<int> row_to_col(static_cast<std::size_t>(pool.rows));
  int k = 0;
  for (auto _ : state) {
    const ilm::AssignmentStatus status = solver.solve(pool.view(k), row_to_col.data(), method);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(row_to_col.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kInstances;
  }
}

void BM_AssignmentGated(benchmark::State& state) {
  const InstancePool pool = make_pool(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  ilm::LinearAssignment solver(pool.rows, pool.cols);
  const ilm::AssignmentMethod method = method_of(state);
  std::vector<int> row_to_col(static_cast<std::size_t>(pool.rows));
  int k = 0;
  for (auto _ : state) {
    const ilm::AssignmentStatus status = solver.solve_gated(pool.view(k), kGate, row_to_col.data(), method);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(row_to_col.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kInstances;
  }
}

BENCHMARK(BM_Assignment)
    ->ArgNames({"rows", "cols", "hungarian"})
    ->Args({4, 4, 0})
    ->Args({8, 31, 0})
    ->Args({12, 31, 0})
    ->Args({4, 4, 1})
    ->Args({8, 31, 1})
    ->Args({12, 31, 1});
BENCHMARK(BM_AssignmentGated)->ArgNames({"rows", "cols", "hungarian"})->Args({10, 31, 0})->Args({10, 31, 1});

}  // namespace
