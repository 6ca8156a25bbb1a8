#pragma once
// Global localization (paper, "Global Localization"): run the iterative solver from several
// hypotheses and keep the one that explains the frame best. Two hypothesis sets:
//  - the rules' start poses: six poses on the own half's touch lines, facing the field;
//  - a grid over the whole field for a robot that is lost or was carried (kidnapped).
// The field is point-symmetric through the centre spot, so from the whole-field grid a pose and
// its mirror fit equally well; the result then says Ambiguous and lists both.

#include <vector>

#include "ilm/core/estimation/iterative_solver.hpp"

namespace ilm {

struct GlobalLocalizerConfig {
  int min_landmarks_exclusive = 5;  ///< accept only frames with more than this many matched landmarks
  double max_mean_error = 0.5;      ///< [m] accept only a mean matching error below this
  /// Start poses: x = -fraction * field_length / 2 on both touch lines, heading into the field
  /// plus each offset. The paper's six are {0.25, 0.5, 0.75} x {0}; with those alone a robot
  /// standing between two of them sometimes converges to a wrong matching that still passes the
  /// acceptance test (tests/unit/test_global_localizer.cpp), so the default is denser (a start
  /// search runs once per game).
  std::vector<double> start_x_fractions = {0.1, 0.25, 0.4, 0.55, 0.7, 0.85};
  std::vector<double> start_heading_offsets = {0.0, -0.4, 0.4};  ///< [rad]
  /// [m] a start solution must lie in the own half (x <= this): the rules break the symmetry there.
  double start_max_x = 0.5;
  double grid_spacing = 1.5;       ///< [m] whole-field grid step
  int grid_headings = 8;           ///< headings tried at each grid position
  int grid_max_iterations = 8;     ///< iterations per hypothesis (a far guess needs more)
  double ambiguity_margin = 0.05;  ///< [m] candidates whose error is within this of the best are kept
  double distinct_distance = 1.0;  ///< [m] candidates closer than this (and heading) are one candidate
  double distinct_heading = 0.5;   ///< [rad]
};

/// One distinct pose that explains the frame.
struct Candidate {
  Pose2 pose;
  double mean_error = 0.0;  ///< [m]
  int inliers = 0;
  double score = 0.0;  ///< [m] mean cost with unmatched observations charged (lower is better)
};

struct GlobalLocalizerResult {
  SolveStatus status = SolveStatus::NotLocalized;  ///< Ok, Ambiguous, NotLocalized or a frame error
  SolveResult best;                                ///< the full result of candidates.front()
  std::vector<Candidate> candidates;               ///< best first; two or more when Ambiguous
  int hypotheses_tried = 0;
};

class GlobalLocalizer {
 public:
  GlobalLocalizer(const FieldMap& map, const IlmConfig& solver_config, const GlobalLocalizerConfig& config);

  /// The start hypotheses of the rules (own half x < 0, touch lines, facing the field).
  const std::vector<Pose2>& start_hypotheses() const { return start_hypotheses_; }
  const std::vector<Pose2>& grid_hypotheses() const { return grid_hypotheses_; }

  /// Tries the start hypotheses (the own half breaks the symmetry, so this is never Ambiguous).
  GlobalLocalizerResult localize_at_start(const std::vector<Observation>& observations);
  /// Tries the whole-field grid.
  GlobalLocalizerResult localize_anywhere(const std::vector<Observation>& observations);
  /// The same, accepting a solution with more than `min_landmarks_exclusive` matches instead of
  /// the config's (a tracker without odometry: Tracker::relocalize()).
  GlobalLocalizerResult localize_anywhere(const std::vector<Observation>& observations,
                                          int min_landmarks_exclusive);
  /// Tries the given hypotheses; with `own_half_only`, solutions beyond start_max_x are refused.
  GlobalLocalizerResult localize(const std::vector<Observation>& observations,
                                 const std::vector<Pose2>& hypotheses, bool own_half_only = false);

  const GlobalLocalizerConfig& config() const { return config_; }

 private:
  bool acceptable(const SolveResult& result, bool own_half_only, int min_landmarks_exclusive) const;
  GlobalLocalizerResult localize(const std::vector<Observation>& observations,
                                 const std::vector<Pose2>& hypotheses, bool own_half_only,
                                 int min_landmarks_exclusive);

  IterativeSolver solver_;
  GlobalLocalizerConfig config_;
  std::vector<Pose2> start_hypotheses_, grid_hypotheses_;
  SolveResult scratch_;
};

}  // namespace ilm
