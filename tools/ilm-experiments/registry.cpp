// The list of experiments, in the paper's order. Adding one is one function and one line here.
#include "experiment.hpp"

namespace ilm::experiments {

const std::vector<Experiment>& experiments() {
  static const std::vector<Experiment> list = {
      {"assignment", "Assignment solvers", "Data Association", run_assignment_timing, ""},
      {"pose_estimation", "Pose estimation: DLT against Kabsch", "Pose Estimation", run_pose_estimation, ""},
      {"ilm_time", "ILM time per frame, at most 4 iterations", "Iterative Landmark Matching",
       run_ilm_frame_time, ""},
      {"heat_maps", "ILM against ICP from a bad initial guess", "ILM vs ICP", run_heat_maps, ""},
      {"field_rates", "Correct-matching rate over the whole field", "ILM vs ICP", run_field_matching_rates,
       ""},
      {"simulation", "Simulation: the goal-area rectangle", "Simulation", run_simulation, ""},
      {"amcl", "ILM against aMCL", "Field Test", run_field_test, ""},
  };
  return list;
}

}  // namespace ilm::experiments
