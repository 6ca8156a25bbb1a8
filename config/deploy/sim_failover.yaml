# The simulated robot with both solvers (hot swap, docs/services.md): ilm-solver is primary,
# ilm-amcl runs beside it as the backup. pose_estimate has EXCLUSIVE ownership
# (config/dds/topics.xml): fusion and the monitor take the estimates of the strongest live solver
# (--strength) and fall back to the other within 250 ms when it dies or stops; the restarted ILM
# solver takes over again. The monitor's report.json has pose_source_changes and failover_gap_ms.
# Run it with
#   build/release/tools/ilm-launch config/deploy/sim_failover.yaml --duration 60
# and, from another terminal, try
#   pkill -KILL -x ilm-solver                                  (a crash: amcl takes over)
#   build/release/tools/ilm-ctl --readers 3 primary amcl       (on purpose; `primary ilm` back)
# Keys as in config/deploy/sim.yaml.
name: sim_failover
domain: 0
duration: 0
processes:
  - command: ilm-monitor
    pass_out_dir: true
    # On a terminal, its live view refreshes in place at the bottom of ilm-launch's screen.
    terminal: true
  - command: ilm-fusion
    component: fusion
    args: [--config, config/localizer/ilm.yaml]
    restart: on-failure
  # The primary: the higher ownership strength.
  - command: ilm-solver
    component: solver
    args: [--config, config/localizer/ilm.yaml, --field, config/field/adult_size.yaml, --strength, "20"]
    restart: on-failure
    max_restarts: 10
  # The backup: same inputs (plus odometry) and output, solver "amcl".
  - command: ilm-amcl
    component: amcl
    args: [--config, config/localizer/ilm.yaml, --field, config/field/adult_size.yaml, --strength, "10"]
    restart: on-failure
    max_restarts: 10
  - command: ilm-perception
    component: perception
    args: [--config, config/services/perception.yaml]
    restart: on-failure
  - command: ilm-sim
    args: [--config, config/services/sim.yaml]
    start_delay: 1.0
