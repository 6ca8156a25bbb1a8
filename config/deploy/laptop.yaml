# What runs offboard, on the laptop beside the field (docs/deployments.md): the primary solver and
# the operator's monitor. Run it on the laptop with
#   ILM_DDS_ADDRESS=<laptop IP> ILM_DDS_PEERS=<robot IP> build/release/tools/ilm-launch config/deploy/laptop.yaml
# while config/deploy/robot.yaml runs on the robot. The solver reads the robot's landmarks and
# fused_state over the link and publishes pose_estimate at strength 20, above the robot's onboard
# solver (10): fusion on the robot takes these estimates while they arrive. Keys as in
# config/deploy/robot.yaml; the laptop's systemd units (ilm-laptop.target) are generated from
# this file as the robot's are from robot.yaml.
name: laptop
domain: 0
duration: 0
dds_profiles: config/dds/two_host.xml
systemd:
  target: ilm-laptop.target
  description: ILM localization on the laptop
processes:
  - command: ilm-monitor
    description: monitor and recorder (report.json, log.jsonl, trajectory.png under /var/lib/ilm), on the laptop
    pass_out_dir: true
    # On a terminal, its live view refreshes in place at the bottom of ilm-launch's screen.
    terminal: true
    # Under systemd there is no terminal for the live view; the files go to the state directory.
    systemd: {args: [--no-live], out_dir: /var/lib/ilm/monitor}
  - command: ilm-solver
    name: ilm-solver-offboard
    description: offboard ILM solver, the primary (ownership strength 20), on the laptop
    args: [--config, config/localizer/ilm.yaml, --field, config/field/adult_size.yaml, --strength, "20",
           --solver-name, ilm-offboard, --process-name, ilm-solver-offboard]
    restart: on-failure
    max_restarts: 100
  # For config/dds/two_host_discovery.xml: a unit only (ilm-launch does not start it; the team
  # network's server runs on one machine), enabled by hand (deploy/systemd/README.md).
  - command: ilm-discovery-server
    launch: false
    description: the team network's discovery server (with two_host_discovery.xml), on the laptop
    restart: on-failure
