#pragma once
// Configuration of the iterative solvers (ILM and the ICP baseline). Defaults follow the paper;
// every field is a key of config/localizer/*.yaml (parsed in common/config, not here).

#include <cstdint>

#include "ilm/core/assignment/assignment.hpp"
#include "ilm/core/estimation/pose_estimation.hpp"

namespace ilm {

/// How observations are associated with map landmarks (paper, "Data Association").
enum class MatchingMode {
  Separate,   ///< one assignment per landmark type: an L only matches an L
  Identical,  ///< one assignment over all landmarks, types ignored (robust to misclassification)
  Both,       ///< run both and keep the one with the lower error (the paper's choice)
};

/// How each iteration associates points: ILM's optimal one-to-one assignment, or ICP's nearest
/// neighbour (several observations may take the same landmark; paper, "Iterative Closest Point").
enum class Association { OptimalAssignment, NearestNeighbour };

/// Outlier dropping (paper, "Outlier Dropping"): when the mean matching error exceeds
/// `mean_error_threshold` and more than `min_landmarks_exclusive` landmarks are seen, RANSAC over
/// 3-pair subsets finds the inliers and the pose is re-estimated from them.
struct OutlierConfig {
  bool enabled = true;
  double mean_error_threshold = 0.5;  ///< [m]
  /// [m] a single match with a larger residual also triggers RANSAC (0 = the paper's test only):
  /// two false detections among eight true ones keep the mean under 0.5 m yet bias the pose.
  double max_residual = 1.0;
  int min_landmarks_exclusive = 5;  ///< RANSAC needs more than this many matches
  double inlier_threshold = 0.75;   ///< [m] residual under which a pair supports a hypothesis
  int ransac_iterations = 60;       ///< random 3-subsets tried (all subsets when fewer exist)
  std::uint32_t seed = 1;           ///< fixed seed: a frame always gives the same answer
};

struct IlmConfig {
  Association association = Association::OptimalAssignment;
  MatchingMode matching = MatchingMode::Both;
  AssignmentMethod assignment = AssignmentMethod::JonkerVolgenantCrouse;
  PoseEstimator estimator = PoseEstimator::Kabsch;
  int max_iterations = 4;             ///< 1 = a single match-and-estimate step (paper's "iteration 1")
  double convergence_epsilon = 1e-9;  ///< [m, rad] pose change below which iteration stops
  double max_match_distance = 0.0;    ///< [m] gating distance; 0 = every observation is matched
  /// [m] cost charged per unmatched observation when comparing separate and identical matching,
  /// so that matching fewer observations is not mistaken for a better fit (the gate when gating is on).
  double unmatched_cost = 1.0;
  /// Fewer matched observations give TooFewLandmarks. 2: a two-landmark pose is poor alone but,
  /// with its covariance, worth fusing (config/localizer/ilm.yaml says what it measured).
  int min_landmarks = 2;
  int max_observations = 64;       ///< larger frames give TooManyLandmarks (no allocation per frame)
  double duplicate_radius = 0.05;  ///< [m] same-type detections closer than this are one detection
  /// [m] a frame with a landmark farther than this from the robot is malformed (InvalidInput): no
  /// camera sees a field landmark 100 m away, and a corrupt sample must not be matched at all.
  double max_observation_distance = 100.0;
  double max_mean_error = 0.6;  ///< [m] a final mean error above this gives HighError
  /// [m] floor of the residual sigma used for the covariance: the detector's per-coordinate noise
  /// (the paper's uniform +-0.5 m has sigma 0.29 m)
  double min_sigma = 0.3;
  /// Observations that carry a covariance (camera projections) are weighted in the pose fit by
  /// confidence x min_sigma^2 / (their mean variance), so a far point, uncertain in range, counts
  /// less than a near one; observations without one keep their confidence as the weight.
  bool covariance_weighting = true;
  /// [m] floor of an observation's sigma in that weight: no single point may dominate the fit.
  double min_point_sigma = 0.03;
  OutlierConfig outliers;
};

}  // namespace ilm
