# The simulated robot of sim.yaml with the robot's components in one process (docs/composition.md):
# ilm-node runs fusion, the ILM solver and perception on one DDS participant, where Fast DDS hands
# their samples to one another intra-process; the simulator and the monitor run apart, as the
# robot's camera and state estimator and the laptop's recorder would, and every topic still goes
# out over DDS to them. Run it with
#   build/release/tools/ilm-launch config/deploy/sim_composed.yaml --duration 60
# Keys as in sim.yaml, plus
#   compose     true: the processes with a `component` run as one ilm-node process, each with its
#               own args, in their order, where the first of them is; false: each runs alone
#   component   the process's name as a component of ilm-node (perception, solver, amcl, fusion,
#               gamecontroller); its args are the same either way
name: sim-composed
domain: 0
duration: 0
compose: true
processes:
  - command: ilm-monitor
    pass_out_dir: true
    terminal: true
    restart: on-failure
  # The consumers first, as in sim.yaml, so that the node's first samples find their readers.
  - command: ilm-fusion
    component: fusion
    args: [--config, config/localizer/ilm.yaml]
    restart: on-failure
  - command: ilm-solver
    component: solver
    args: [--config, config/localizer/ilm.yaml, --field, config/field/adult_size.yaml]
    restart: on-failure
  - command: ilm-perception
    component: perception
    args: [--config, config/services/perception.yaml]
    restart: on-failure
  - command: ilm-sim
    args: [--config, config/services/sim.yaml]
    start_delay: 1.0
    pass_out_dir: true
    restart: on-failure
