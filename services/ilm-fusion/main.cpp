// ilm-fusion: the odometry/pose fusion process. Reads `odometry` and `pose_estimate`, publishes
// `fused_state` on every odometry sample and after every fused estimate, and `health` every second
// (README, "Processes and topics"). On start it resumes from the transient-local `fused_state` of
// its robot when a previous instance's writer still holds one, else from the checkpoint file a
// killed instance left behind (state_file.hpp); a clean stop removes the checkpoint. It shares the
// fused state with the team on `team/pose` (partition team_<team>) at --team-rate (team_sharing.hpp).
//
//   ilm-fusion [--domain N] [--robot-id ID] [--config FILE] [--dds-profiles FILE]
//              [--buffer-seconds S] [--state-file PATH] [--state-max-age S] [--duration S]
//              [--process-name NAME] [--team NAME] [--team-rate HZ]
#include <stdexcept>

#include "fusion_service.hpp"
#include "ilm/config/localizer_config.hpp"
#include "ilm/core/team/teammate_table.hpp"

int main(int argc, char** argv) {
  using namespace ilm;
  ilm::dds::ServiceOptions defaults;
  defaults.process_name = "ilm-fusion";
  ilm::dds::Service service(
      {"ILM fusion: odometry + pose_estimate -> fused_state over DDS.", "robot whose samples to fuse"},
      defaults);
  CLI::App& cli = service.cli();
  FusionOptions o;
  cli.add_option("--config", o.config_path,
                 "localizer YAML (config/localizer/ilm.yaml: `fusion.filter`, `ekf:`); default built-in");
  cli.add_option("--buffer-seconds", o.app.buffer_seconds,
                 "odometry history [s] for replaying late pose estimates")
      ->check(CLI::Range(0.05, 30.0));
  cli.add_option("--state-file", o.state_file,
                 "checkpoint of the fused state for a restart after a crash ('default': "
                 "$XDG_RUNTIME_DIR or /tmp/ilm-fusion-<robot>-domain<N>.json; '': none)");
  cli.add_option("--state-max-age", o.state_max_age, "[s] an older checkpoint is ignored")
      ->check(CLI::NonNegativeNumber);
  // Every robot of a team must use the same name (and the security permissions grant its partition).
  cli.add_option("--team", o.team, "team whose team/pose partition (team_<NAME>) to publish in")
      ->capture_default_str()
      ->envname("ILM_TEAM");
  cli.add_option("--team-rate", o.team_rate, "team/pose publications per second (0: do not share)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  return service.run(argc, argv, [&](ilm::dds::ServiceContext& context) {
    const ilm::dds::ServiceOptions& shared = context.options();
    o.app.robot_id = shared.robot_id;
    o.app.process_name = shared.process_name;
    if (o.team_rate > 0.0 && !valid_team_name(o.team))
      throw std::invalid_argument("--team '" + o.team + "': expected 1 to 32 characters of A-Z a-z 0-9 _ -");
    const LocalizerConfig config =
        o.config_path.empty() ? LocalizerConfig{} : load_localizer_config(o.config_path);
    if (o.state_file == "default") o.state_file = default_checkpoint_path(shared.robot_id, shared.domain);
    const auto checkpoint = load_recent_checkpoint(o.state_file, o.state_max_age);
    return std::make_unique<FusionService>(context.participant(), config, o, checkpoint, shared.domain);
  });
}
