// ilm-monitor: watches one robot's topics and every process's health (README, "DDS services"),
// records landmarks frames and odometry as log.jsonl (readable by ilm-localize and
// `ilm-perception --replay`), and at exit writes report.json and trajectory.png into --out. With
// --team it also watches every robot of that team on team/pose (tracker issue 7): their accuracy
// against ground truth and the age of their newest pose, in the view, the report and the figure.
//
//   ilm-monitor [--domain N] [--robot-id ID] [--team NAME] [--out DIR] [--field FILE]
//               [--dds-profiles FILE] [--duration S] [--no-live]
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "figure.hpp"
#include "ilm/config/field_config.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/participant.hpp"
#include "ilm/dds/shutdown.hpp"
#include "ilm/dds/team.hpp"
#include "live_view.hpp"
#include "monitor_app.hpp"
#include "report.hpp"

int main(int argc, char** argv) {
  using namespace ilm;
  namespace fs = std::filesystem;
  ilm::dds::ShutdownSignal shutdown;  // before any thread exists
  CLI::App cli{"ILM monitor: statistics, recording and figures of a running service set."};
  int domain = 0;
  double duration = 0.0;
  bool no_live = false;
  std::string out_dir = ".", field_path, profiles = ilm::dds::default_profiles_path();
  MonitorConfig config;
  cli.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->envname("ILM_DDS_DOMAIN");
  cli.add_option("--robot-id", config.robot_id, "robot whose topics to watch")->envname("ILM_ROBOT_ID");
  cli.add_option("--team", config.team, "team whose robots to watch on team/pose (default: none)")
      ->envname("ILM_TEAM");
  cli.add_option("--out", out_dir, "run folder for report.json, log.jsonl, trajectory.png");
  cli.add_option("--field", field_path, "field YAML for the figure; default RoboCup AdultSize");
  cli.add_option("--dds-profiles", profiles, "Fast DDS XML profiles (default: loopback only)")
      ->envname("ILM_DDS_PROFILES");
  cli.add_option("--duration", duration, "stop after S seconds (0: run until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  cli.add_flag("--no-live", no_live, "print no periodic status");
  CLI11_PARSE(cli, argc, argv);
  spdlog::set_default_logger(spdlog::stderr_color_mt("ilm-monitor"));

  try {
    const FieldDimensions field =
        field_path.empty() ? FieldDimensions::adult_size() : load_field_map(field_path).dimensions();
    fs::create_directories(out_dir);
    const std::string report_path = (fs::path(out_dir) / "report.json").string();
    const std::string log_path = (fs::path(out_dir) / "log.jsonl").string();
    const std::string figure_path = (fs::path(out_dir) / "trajectory.png").string();
    config.log_path = log_path;
    ilm::dds::Participant participant(domain, profiles, "ilm-monitor");
    MonitorApp app(participant, config);
    spdlog::info("monitoring '{}' on domain {}, recording to {}", config.robot_id, domain, log_path);
    if (!config.team.empty())
      spdlog::info("watching team '{}' on team/pose ({})", config.team,
                   ilm::dds::team_partition(config.team));
    LiveView view(stdout);
    const auto start = std::chrono::steady_clock::now();
    while (!shutdown.wait_for(std::chrono::milliseconds(1000))) {
      const double now = ilm::dds::now_seconds();
      app.sample_team(now);  // the teammates' ages once a second, for the view and max_age_s
      if (!no_live) view.update(app.counters(), now);
      if (duration > 0.0 &&
          std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(duration))
        break;
    }
    // The report first: it is what a SIGTERM within 2 s must still leave behind.
    app.close_log();
    const double end = ilm::dds::now_seconds();
    app.sample_team(end);  // the newest team/pose of each robot as the reader holds it at the end
    const MonitorSnapshot snapshot = app.snapshot();
    const nlohmann::json report = make_report(snapshot, end);
    write_report(report_path, report);
    if (!write_trajectory_figure(figure_path, field, snapshot, config.robot_id))
      spdlog::warn("cannot write {}", figure_path);
    std::printf(
        "ilm-monitor: %lld fused states vs ground truth: position RMSE %.3f m (max %.3f m), heading RMSE "
        "%.2f "
        "deg; latency p50 %.1f ms p99 %.1f ms\n  report %s\n  log %s\n  figure %s\n",
        static_cast<long long>(report["matched_states"].get<long>()), report["position_rmse_m"].get<double>(),
        report["max_position_error_m"].get<double>(), report["orientation_rmse_deg"].get<double>(),
        report["latency_ms"]["p50"].get<double>(), report["latency_ms"]["p99"].get<double>(),
        report_path.c_str(), log_path.c_str(), figure_path.c_str());
    const auto figure3 = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
    if (!config.team.empty())
      for (const auto& [robot, r] : report["team"]["robots"].items())
        std::printf("  team %s/%s: %lld team/pose vs ground truth, position RMSE %.3f m, latest age %.3f s\n",
                    config.team.c_str(), robot.c_str(),
                    static_cast<long long>(r["matched_poses"].get<long>()), figure3(r["position_rmse_m"]),
                    figure3(r["latest_age_s"]));
    std::fflush(stdout);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
