// ilm-node: the robot's components in one process (ilm/dds/component_host.hpp,
// docs/composition.md): perception, solver (ILM), amcl, fusion and gamecontroller, each the
// same component its own executable runs, with the same options and health. In one process they
// share one DDS participant, and Fast DDS delivers their samples to one another intra-process,
// while every topic still reaches the other processes (monitor, offboard solver, ROS) as before.
//
//   ilm-node [--domain N] [--dds-profiles FILE] [--robot-id ID] [--duration S] [--process-name NAME]
//            [--components a,b,...] COMPONENT [its options] [COMPONENT [its options]]...
//
// e.g. ilm-node --components perception,solver,fusion, or with files:
//   ilm-node fusion --config config/localizer/ilm.yaml
//            solver --config config/localizer/ilm.yaml --field config/field/adult_size.yaml
//            perception --config config/services/perception.yaml
// (one command line). config/deploy/sim_composed.yaml runs it from a deployment.
#include "amcl_component.hpp"
#include "fusion_component.hpp"
#include "gamecontroller_component.hpp"
#include "ilm/dds/component_host.hpp"
#include "ilm_solver_component.hpp"
#include "perception_component.hpp"

int main(int argc, char** argv) {
  ilm::dds::ComponentHost host(
      "ILM node: the robot's localization components in one process.",
      {ilm::perception_component(), ilm::ilm_solver_component(), ilm::amcl_component(),
       ilm::fusion_component(), ilm::gamecontroller_component()});
  return host.run(argc, argv);
}
