// The list of experiments, in the paper's order. Adding one is one function and one line here;
// experiment 7 (ILM vs aMCL, paper "Field Test") waits for the aMCL solver of common/core.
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
      {"amcl", "ILM against aMCL", "Field Test", nullptr,
       "The aMCL solver (Kim and Min's augmented MCL, 200 particles) is being written in common/core; "
       "this experiment will compare its accuracy and time per frame with ILM (paper: aMCL 0.0114 s per "
       "frame, about ten times slower than ILM, position RMSE 0.241-0.294 m against ILM's 0.185-0.214 m) "
       "once it exists."},
  };
  return list;
}

}  // namespace ilm::experiments
