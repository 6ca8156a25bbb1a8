#pragma once
// Internal: RANSAC over 3-pair subsets of matched pairs (paper, "Outlier Dropping").

#include <cstdint>
#include <vector>

#include "estimation/rigid_transform.hpp"
#include "ilm/core/estimation/ilm_config.hpp"
#include "ilm/core/model/pose2.hpp"

namespace ilm::detail {

class Ransac {
 public:
  /// Marks inlier[i] for the hypothesis with the most pairs within `inlier_threshold` (ties: lower
  /// summed residual). Tries every 3-subset when there are at most `iterations` of them, otherwise
  /// `iterations` random ones from a generator seeded with `seed`, so a frame always gives the same
  /// answer. Returns the inlier count (0 when no subset gave a pose).
  int find_inliers(const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world, const double* weights,
                   int count, const OutlierConfig& config, char* inlier);

 private:
  /// Inliers of the transform fitted to pairs (a, b, c), which goes to `hypothesis`; returns the
  /// count and the summed residual (0 and 0 when the three give no fit).
  static int score_triple(int a, int b, int c, const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world,
                          const double* weights, int count, double threshold, double& residual_sum,
                          RigidTransform& hypothesis);
};

}  // namespace ilm::detail
