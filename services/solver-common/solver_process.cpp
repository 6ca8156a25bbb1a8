#include "solver_process.hpp"

#include <spdlog/spdlog.h>

#include "ilm/config/field_config.hpp"
#include "ilm/dds/service.hpp"

namespace ilm {
namespace {

/// The solver's own options, beside the shared ones (dds/service.hpp).
struct SolverOptions {
  std::string field_path, config_path;
  std::string solver_name;
  int strength = 0;
  std::string team;  ///< SolverIdentity::team
};

/// The field, the algorithm on it and the node around them: `health` once a second until the
/// process stops.
class SolverService : public dds::ServiceApplication {
 public:
  SolverService(const SolverProcess& process, FieldMap map, const GamePlacements& placements,
                const LocalizerConfig& config, dds::Participant& participant, const SolverIdentity& identity)
      : map_(std::move(map)),
        config_(config),
        identity_(identity),
        algorithm_(process.make_algorithm(SolverSetup{participant, map_, config_, identity_})),
        node_(participant, *algorithm_, identity_, config_.tracker, {map_.dimensions(), placements}) {}
  int strength() const { return node_.strength(); }
  void stop() override {
    node_.publish_health(msg::HEALTH_STOPPING, "stopping");
    spdlog::info("stopping after {} frames", node_.frames_solved());
  }

 private:
  void publish_health() override { node_.publish_health(msg::HEALTH_OK, "running"); }

  // What the algorithm was made from: it may keep references to them.
  FieldMap map_;
  LocalizerConfig config_;
  SolverIdentity identity_;
  // The algorithm before the node, so that it outlives the node's readers that call it.
  std::unique_ptr<SolverAlgorithm> algorithm_;
  SolverNode node_;
};

}  // namespace

dds::Component solver_component(const SolverProcess& process) {
  dds::Component component;
  component.name = process.component_name;
  component.spec = {process.title, "robot whose frames to solve"};
  component.process_name = process.defaults.process_name;
  component.declare = [process](CLI::App& cli) -> dds::ServiceFactory {
    auto options = std::make_shared<SolverOptions>(
        SolverOptions{"", "", process.defaults.solver_name, process.defaults.strength, ""});
    SolverOptions& declared = *options;
    cli.add_option("--field", declared.field_path, "field YAML; default RoboCup AdultSize");
    cli.add_option("--config", declared.config_path, process.config_help);
    cli.add_option("--solver-name", declared.solver_name, "name in pose_estimate.solver");
    cli.add_option("--strength", declared.strength, process.strength_help)->check(CLI::Range(0, 999));
    cli.add_option("--team", declared.team,
                   "team whose team/pose (partition team_<NAME>) tells a relocalized pose from its mirror");
    return [process, options](dds::ServiceContext& context) -> std::unique_ptr<dds::ServiceApplication> {
      const SolverOptions& o = *options;
      const dds::ServiceOptions& shared = context.options();
      const SolverIdentity identity{shared.robot_id, o.solver_name, shared.process_name, o.strength, o.team};
      FieldMap map = o.field_path.empty() ? FieldMap::from_dimensions(FieldDimensions::adult_size())
                                          : load_field_map(o.field_path);
      const GamePlacements placements = o.field_path.empty() ? default_placements(map.dimensions())
                                                             : load_field_config(o.field_path).placements;
      const LocalizerConfig config =
          o.config_path.empty() ? LocalizerConfig{} : load_localizer_config(o.config_path);
      auto app = std::make_unique<SolverService>(process, std::move(map), placements, config,
                                                 context.participant(), identity);
      spdlog::info("{} landmarks of '{}' on domain {}, ownership strength {}", process.describe(config),
                   identity.robot_id, shared.domain, app->strength());
      return app;
    };
  };
  return component;
}

}  // namespace ilm
