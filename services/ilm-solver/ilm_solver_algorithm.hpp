#pragma once
// ilm-solver's algorithm behind the shared solver node (solver-common/solver_node.hpp, which owns
// the topics): ILM through the core's Tracker, with the latest usable `fused_state` as the guess
// (global localization when there is none or the robot is lost, outlier dropping). On `control`:
// CONTROL_SET_POSE puts the tracker at the pose, CONTROL_RELOCALIZE starts it afresh. On
// `game_state` (solver_node.hpp): a carried, penalized robot holds; placed by the game (a half's
// start, back from a penalty, a shoot-out) it localizes from the rules' poses only. With a team,
// where the teammates stand tells a relocalized pose from its mirror (Tracker::set_teammates()).

#include <optional>

#include "ilm/core/tracking/tracker.hpp"
#include "solver_algorithm.hpp"

namespace ilm {

class IlmSolverAlgorithm final : public SolverAlgorithm {
 public:
  /// `map` must outlive the algorithm: a relocalization makes a new tracker on it.
  IlmSolverAlgorithm(const FieldMap& map, const IlmConfig& solver_config,
                     const TrackerConfig& tracker_config);

  SolverAnswer solve(const SolverFrame& frame, const dds::FusedPrior* prior) override;
  void set_pose(const Pose2& T_world_body, double last_frame_stamp) override;
  void relocalize() override;
  void hold() override { tracker_->hold(); }
  void place(const std::vector<Pose2>& hypotheses, bool own_half_only) override {
    tracker_->place(hypotheses, own_half_only);
  }
  /// The tracker keeps a fix or a mirrored candidate off a teammate's spot (Tracker::set_teammates()).
  void set_teammates(const std::vector<Eigen::Vector2d>& positions) override {
    tracker_->set_teammates(positions);
  }
  /// Yes: the tracker would otherwise take the pose the operator corrected as its guess.
  bool forgets_prior_on_command() const override { return true; }

 private:
  const FieldMap& map_;
  IlmConfig solver_config_;
  TrackerConfig tracker_config_;
  std::optional<Tracker> tracker_;  ///< re-made by CONTROL_RELOCALIZE
};

}  // namespace ilm
