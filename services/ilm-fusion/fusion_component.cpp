#include "fusion_component.hpp"

#include <memory>
#include <stdexcept>

#include "fusion_service.hpp"
#include "ilm/config/localizer_config.hpp"
#include "ilm/core/team/teammate_table.hpp"

namespace ilm {

dds::Component fusion_component() {
  dds::Component component;
  component.name = "fusion";
  component.spec = {"ILM fusion: odometry + pose_estimate -> fused_state over DDS.",
                    "robot whose samples to fuse"};
  component.process_name = "ilm-fusion";
  component.declare = [](CLI::App& cli) -> dds::ServiceFactory {
    auto options = std::make_shared<FusionOptions>();
    FusionOptions& declared = *options;
    cli.add_option("--config", declared.config_path,
                   "localizer YAML (config/localizer/ilm.yaml: `fusion.filter`, `ekf:`); default built-in");
    cli.add_option("--buffer-seconds", declared.app.buffer_seconds,
                   "odometry history [s] for replaying late pose estimates")
        ->check(CLI::Range(0.05, 30.0));
    cli.add_option("--state-file", declared.state_file,
                   "checkpoint of the fused state for a restart after a crash ('default': "
                   "$XDG_RUNTIME_DIR or /tmp/ilm-fusion-<robot>-domain<N>.json; '': none)");
    cli.add_option("--state-max-age", declared.state_max_age, "[s] an older checkpoint is ignored")
        ->check(CLI::NonNegativeNumber);
    // Every robot of a team must use the same name (and the security permissions grant its partition).
    cli.add_option("--team", declared.team, "team whose team/pose partition (team_<NAME>) to publish in")
        ->capture_default_str()
        ->envname("ILM_TEAM");
    cli.add_option("--team-rate", declared.team_rate, "team/pose publications per second (0: do not share)")
        ->check(CLI::Range(0.0, 100.0))
        ->capture_default_str();
    return [options](dds::ServiceContext& context) -> std::unique_ptr<dds::ServiceApplication> {
      FusionOptions o = *options;
      const dds::ServiceOptions& shared = context.options();
      o.app.robot_id = shared.robot_id;
      o.app.process_name = shared.process_name;
      if (o.team_rate > 0.0 && !valid_team_name(o.team))
        throw std::invalid_argument("--team '" + o.team +
                                    "': expected 1 to 32 characters of A-Z a-z 0-9 _ -");
      const LocalizerConfig config =
          o.config_path.empty() ? LocalizerConfig{} : load_localizer_config(o.config_path);
      if (o.state_file == "default") o.state_file = default_checkpoint_path(shared.robot_id, shared.domain);
      const auto checkpoint = load_recent_checkpoint(o.state_file, o.state_max_age);
      return std::make_unique<FusionService>(context.participant(), config, o, checkpoint, shared.domain);
    };
  };
  return component;
}

}  // namespace ilm
