// ilm-monitor: watches one robot's topics and every process's health (README, "DDS services"),
// records landmarks frames and odometry as log.jsonl (readable by ilm-localize and
// ilm-log-player) and every topic as MCAP (run.mcap: Foxglove opens it), and at exit writes
// report.json and trajectory.png into --out. With
// --team it also watches every robot of that team on team/pose: their accuracy against ground
// truth and the age of their newest pose, in the view, the report and the figure.
//
//   ilm-monitor [--domain N] [--robot-id ID] [--team NAME] [--out DIR] [--field FILE]
//               [--dds-profiles FILE] [--duration S] [--no-live] [--mcap FILE | --no-mcap]
//               [--http ADDRESS:PORT | --http '']   (the live view: web_view.hpp)
#include "ilm/config/field_config.hpp"
#include "monitor_service.hpp"

int main(int argc, char** argv) {
  using namespace ilm;
  ilm::dds::ServiceOptions defaults;
  defaults.process_name = "ilm-monitor";
  ilm::dds::ServiceSpec spec{"ILM monitor: statistics, recording and figures of a running service set.",
                             "robot whose topics to watch"};
  spec.process_name_option = false;
  ilm::dds::Service service(spec, defaults);
  CLI::App& cli = service.cli();
  MonitorOptions o;
  cli.add_option("--team", o.team, "team whose robots to watch on team/pose (default: none)")
      ->envname("ILM_TEAM");
  cli.add_option("--out", o.out_dir, "run folder for report.json, log.jsonl, trajectory.png");
  cli.add_option("--field", o.field_path, "field YAML for the figure; default RoboCup AdultSize");
  cli.add_flag("--no-live", o.no_live, "print no periodic status");
  cli.add_option("--mcap", o.mcap_path, "MCAP file of every topic (default: run.mcap in --out)");
  cli.add_flag("--no-mcap", o.no_mcap, "record no MCAP file");
  cli.add_option("--http", o.http,
                 "ADDRESS:PORT of the live view in a browser (docs/web-view.md); '' for none; a port in use "
                 "is a warning")
      ->capture_default_str()
      ->check([](const std::string& value) {
        if (value.empty()) return std::string();
        try {
          web::parse_http_address(value);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      });
  return service.run(argc, argv, [&](ilm::dds::ServiceContext& context) {
    const ilm::dds::ServiceOptions& shared = context.options();
    const FieldMap field = o.field_path.empty() ? FieldMap::from_dimensions(FieldDimensions::adult_size())
                                                : load_field_map(o.field_path);
    return std::make_unique<MonitorService>(context.participant(), o, field, shared.robot_id, shared.domain);
  });
}
