// ilm-amcl: the augmented Monte Carlo localization solver process (the paper's aMCL baseline),
// a drop-in for ilm-solver. Reads `landmarks`, `odometry` and `fused_state`, publishes
// `pose_estimate` (solver "amcl") and `health`; `control` swaps the primary solver (README,
// "Processes and topics"). Run it beside ilm-solver as a backup: readers take the
// estimates of the strongest live solver (--strength) and fall back to the other within 250 ms.
// Its command line and run loop are the solvers' shared ones (solver-common/solver_process.hpp):
//
//   ilm-amcl [--domain N] [--robot-id ID] [--field FILE] [--config FILE] [--dds-profiles FILE]
//            [--solver-name NAME] [--process-name NAME] [--strength N] [--duration S]
#include "amcl_component.hpp"

int main(int argc, char** argv) {
  return ilm::dds::run_component(argc, argv, ilm::amcl_component());
}
