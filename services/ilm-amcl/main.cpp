// ilm-amcl: the augmented Monte Carlo localization solver process (the paper's aMCL baseline),
// a drop-in for ilm-solver. Reads `landmarks`, `odometry` and `fused_state`, publishes
// `pose_estimate` (solver "amcl") and `health`; `control` swaps the primary solver (README,
// "Processes and topics"). Run it beside ilm-solver as a backup: readers take the
// estimates of the strongest live solver (--strength) and fall back to the other within 250 ms.
// Its command line and run loop are the solvers' shared ones (solver-common/solver_process.hpp):
//
//   ilm-amcl [--domain N] [--robot-id ID] [--field FILE] [--config FILE] [--dds-profiles FILE]
//            [--solver-name NAME] [--process-name NAME] [--strength N] [--duration S]
#include "amcl_solver_algorithm.hpp"
#include "solver_process.hpp"

int main(int argc, char** argv) {
  using namespace ilm;
  SolverProcess process;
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
  return run_solver_process(argc, argv, process);
}
