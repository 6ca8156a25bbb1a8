// ilm-solver: the ILM solver process. Reads `landmarks` and `fused_state`, publishes
// `pose_estimate` and `health` (README, "Processes and topics"). Its command line and run loop are
// the solvers' shared ones (solver-common/solver_process.hpp):
//
//   ilm-solver [--domain N] [--robot-id ID] [--field FILE] [--config FILE] [--dds-profiles FILE]
//              [--solver-name NAME] [--process-name NAME] [--strength N] [--duration S]
#include "ilm_solver_algorithm.hpp"
#include "solver_process.hpp"

int main(int argc, char** argv) {
  using namespace ilm;
  SolverProcess process;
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
  return run_solver_process(argc, argv, process);
}
