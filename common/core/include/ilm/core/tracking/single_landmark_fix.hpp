#pragma once
// A frame that sees one landmark cannot fix a pose (ILM needs two points for x, y and theta), yet
// with a fused prior (paper, "Filtering") it still tells where the robot is: the prior's heading
// turns the landmark's body-frame position into a position fix. aMCL weighs such frames for free;
// an ILM tracker that skipped them drifted on odometry whenever the robot faced a touch line
// (zigzag with the detector's mistakes, seed 3: ILM + EKF 0.143 m against aMCL's 0.113 m, 0.121 m
// with these fixes; over 30 logs, 5 shapes x seeds 3, 5, 6 x paper and hard detections, better in
// 20, within 0.001 m in 10; tools/evaluate_trajectories.sh --amcl 3).
//
// The fix's covariance carries what it does not know: the heading is the prior's, given a wide
// heading_sigma, and its error moves the position along the lever arm (d p / d theta), so the
// filter's correction is essentially the two position dof the landmark measures.

#include "ilm/core/estimation/solve_result.hpp"
#include "ilm/core/model/field_map.hpp"
#include "ilm/core/model/landmark.hpp"
#include "ilm/core/model/pose2.hpp"

namespace ilm {

struct SingleLandmarkConfig {
  /// [m] the landmark must lie this close to where the prior puts the observation; 0 disables
  /// single-landmark fixes.
  double gate = 1.0;
  /// [m] the next landmark of the same type must be this much farther (else the match is a guess).
  double separation = 0.5;
  /// [rad] standard deviation given to the fix's heading (the prior's, not measured).
  double heading_sigma = 0.5;
};

/// The position fix of a one-landmark frame at `prior` (status Ok, one match, covariance as
/// above with `position_sigma` the detection's per-coordinate noise), or false when no landmark
/// of the observation's type matches it unambiguously within the gate. The match's residual and
/// the mean error are the distance at the prior (at the fix it is zero by construction).
bool single_landmark_fix(const FieldMap& map, const Observation& observation, const Pose2& prior,
                         double position_sigma, const SingleLandmarkConfig& config, SolveResult& out);

}  // namespace ilm
