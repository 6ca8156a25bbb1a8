#pragma once
// Iterative Landmark Matching (paper, Algorithm 1) and, with Association::NearestNeighbour, the
// point-to-point ICP baseline (paper, "ILM vs ICP"): transform the observations by the guess,
// associate them with the map, estimate the pose, repeat until the pose stops changing or
// max_iterations is reached; then drop outliers with RANSAC (paper, "Outlier Dropping").

#include <memory>
#include <vector>

#include "ilm/core/estimation/ilm_config.hpp"
#include "ilm/core/estimation/solve_result.hpp"
#include "ilm/core/model/field_map.hpp"
#include "ilm/core/model/landmark.hpp"

namespace ilm {

class IterativeSolver {
 public:
  /// Copies the map. All scratch memory is allocated here, so solve() into a reused SolveResult
  /// performs no heap allocation (tests/unit/test_no_allocation.cpp).
  IterativeSolver(const FieldMap& map, const IlmConfig& config);
  ~IterativeSolver();
  IterativeSolver(IterativeSolver&&) noexcept;
  IterativeSolver& operator=(IterativeSolver&&) noexcept;

  /// Localizes one frame from `guess`. Never throws; the status says what happened.
  void solve(const Observation* observations, int count, const Pose2& guess, SolveResult& out);
  SolveResult solve(const std::vector<Observation>& observations, const Pose2& guess);

  const IlmConfig& config() const;
  const FieldMap& map() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ilm
