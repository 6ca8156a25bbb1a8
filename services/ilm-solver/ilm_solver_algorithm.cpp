#include "ilm_solver_algorithm.hpp"

#include "ilm/dds/convert.hpp"

namespace ilm {

IlmSolverAlgorithm::IlmSolverAlgorithm(const FieldMap& map, const IlmConfig& solver_config,
                                       const TrackerConfig& tracker_config)
    : map_(map),
      solver_config_(solver_config),
      tracker_config_(tracker_config),
      tracker_(std::in_place, map, solver_config, tracker_config) {}

SolverAnswer IlmSolverAlgorithm::solve(const SolverFrame& frame, const dds::FusedPrior* prior) {
  const TrackUpdate& u = tracker_->update(frame.t, frame.observations, prior ? &prior->pose : nullptr,
                                          prior ? &prior->covariance : nullptr);
  const double solve_us = frame.solve_time_us();
  SolverAnswer answer{dds::to_estimate(u.result, frame.robot_id, frame.sample.stamp(),
                                       frame.sample.frame_id(), frame.solver_name, solve_us),
                      u.result.status == SolveStatus::InvalidInput};
  // Fusion restarts from a relocalized pose, as FusedLocalizer does offline: gated against the
  // state it contradicts (the robot was carried), it would never be taken, and the tracker, guided
  // by that state, would be pulled back to the old place.
  answer.estimate.relocalized(u.accepted && u.relocalized);
  return answer;
}

void IlmSolverAlgorithm::set_pose(const Pose2& T_world_body, double last_frame_stamp) {
  tracker_->set_pose(T_world_body, last_frame_stamp);
}

void IlmSolverAlgorithm::relocalize() {
  tracker_.emplace(map_, solver_config_, tracker_config_);  // global localization again
}

}  // namespace ilm
