// ilm-solver: the ILM solver process. Reads `landmarks` and `fused_state`, publishes
// `pose_estimate` and `health` (README, "Processes and topics"). Its command line and run loop are
// the solvers' shared ones (solver-common/solver_process.hpp):
//
//   ilm-solver [--domain N] [--robot-id ID] [--field FILE] [--config FILE] [--dds-profiles FILE]
//              [--solver-name NAME] [--process-name NAME] [--strength N] [--duration S]
#include "ilm_solver_component.hpp"

int main(int argc, char** argv) {
  return ilm::dds::run_component(argc, argv, ilm::ilm_solver_component());
}
