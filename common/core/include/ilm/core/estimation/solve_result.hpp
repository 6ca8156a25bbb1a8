#pragma once
// The value every solve returns: results, not exceptions, on the hot path (docs/algorithm.md).

#include <Eigen/Core>
#include <string_view>
#include <vector>

#include "ilm/core/estimation/ilm_config.hpp"
#include "ilm/core/model/pose2.hpp"

namespace ilm {

enum class SolveStatus {
  Ok,                  ///< pose estimated from enough consistent matches
  TooFewLandmarks,     ///< fewer than IlmConfig::min_landmarks usable observations or matches
  InvalidInput,        ///< a non-finite coordinate, confidence or guess, or an unknown type
  TooManyLandmarks,    ///< more observations than IlmConfig::max_observations
  DegenerateGeometry,  ///< matched points coincide: rotation undetermined
  HighError,           ///< mean error above IlmConfig::max_mean_error even after outlier dropping
  Ambiguous,           ///< global localization: mirrored candidates fit equally well
  NotLocalized,        ///< global localization: no hypothesis met the acceptance test
};

/// One word for logs and JSON: "ok", "too_few_landmarks", "invalid_input", ...
std::string_view to_string(SolveStatus status);

/// One association of an observation (index into the frame given to solve) with a map landmark.
struct Match {
  int observation = -1;
  int landmark = -1;      ///< FieldMap id
  double residual = 0.0;  ///< [m] |T_world_body * p_body - p_world| at the final pose
};

struct SolveResult {
  SolveStatus status = SolveStatus::InvalidInput;
  Pose2 pose;                                                ///< T_world_body; the guess when not Ok
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< of (x [m], y [m], theta [rad])
  int iterations = 0;                                        ///< match-and-estimate steps of the kept run
  int inliers = 0;                                           ///< matches used by the final estimate
  double mean_error = 0.0;                                   ///< [m] mean residual over those matches
  MatchingMode matching_used = MatchingMode::Separate;       ///< Separate or Identical: the run kept
  bool outliers_dropped = false;                             ///< RANSAC ran and removed at least one match
  int duplicates_merged = 0;                                 ///< detections folded into a near-identical one
  std::vector<Match> matches;  ///< the final inlier matches, by observation index

  bool ok() const { return status == SolveStatus::Ok; }
};

}  // namespace ilm
