# What runs offboard, on the laptop beside the field (docs/deployments.md, "Robot and laptop"): the
# primary solver and the operator's monitor. Run it on the laptop with
#   ILM_DDS_ADDRESS=<laptop IP> ILM_DDS_PEERS=<robot IP> build/release/tools/ilm-launch config/deploy/laptop.yaml
# while config/deploy/robot.yaml runs on the robot. The solver reads the robot's landmarks and
# fused_state over the link and publishes pose_estimate at strength 20, above the robot's onboard
# solver (10): fusion on the robot takes these estimates while they arrive. Keys as in
# config/deploy/robot.yaml.
name: laptop
domain: 0
duration: 0
dds_profiles: config/dds/two_host.xml
processes:
  - command: ilm-monitor
    pass_out_dir: true
  - command: ilm-solver
    name: ilm-solver-offboard
    args: [--config, config/localizer/ilm.yaml, --field, config/field/adult_size.yaml, --strength, "20",
           --solver-name, ilm-offboard, --process-name, ilm-solver-offboard]
    restart: on-failure
    max_restarts: 100
