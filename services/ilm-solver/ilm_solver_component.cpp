#include "ilm_solver_component.hpp"

#include <memory>
#include <string>

#include "ilm_solver_algorithm.hpp"
#include "solver_process.hpp"

namespace ilm {

dds::Component ilm_solver_component() {
  SolverProcess process;
  process.component_name = "solver";
  process.title = "ILM solver: landmarks -> pose_estimate over DDS.";
  process.config_help = "localizer YAML (config/localizer/ilm.yaml); default built-in";
  process.strength_help =
      "pose_estimate ownership rank: the live solver with the highest is primary (ilm-amcl: 10)";
  process.defaults.solver_name = "ilm";
  process.defaults.process_name = "ilm-solver";
  process.defaults.strength = 20;
  process.make_algorithm = [](const SolverSetup& setup) {
    return std::make_unique<IlmSolverAlgorithm>(setup.map, setup.config.solver, setup.config.tracker);
  };
  process.describe = [](const LocalizerConfig&) { return std::string("solving"); };
  return solver_component(process);
}

}  // namespace ilm
