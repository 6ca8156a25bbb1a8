#include "amcl_component.hpp"

#include <memory>
#include <string>

#include "amcl_solver_algorithm.hpp"
#include "solver_process.hpp"

namespace ilm {

dds::Component amcl_component() {
  SolverProcess process;
  process.component_name = "amcl";
  process.title = "aMCL solver: landmarks + odometry -> pose_estimate over DDS.";
  process.config_help = "localizer YAML (config/localizer/ilm.yaml, `amcl:`); default built-in";
  process.strength_help =
      "pose_estimate ownership rank: the live solver with the highest is primary (ilm-solver: 20)";
  process.defaults.solver_name = "amcl";
  process.defaults.process_name = "ilm-amcl";
  process.defaults.strength = 10;
  process.make_algorithm = [](const SolverSetup& setup) {
    return std::make_unique<AmclSolverAlgorithm>(setup.participant, setup.map, setup.config.amcl,
                                                 setup.identity.robot_id);
  };
  process.describe = [](const LocalizerConfig& config) {
    return "aMCL with " + std::to_string(config.amcl.particles) + " particles on";
  };
  return solver_component(process);
}

}  // namespace ilm
