#include "monitor_service.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "figure.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/team.hpp"
#include "report.hpp"

namespace ilm {
namespace {

namespace fs = std::filesystem;

/// The config of the app, with the run folder made.
MonitorConfig monitor_config(const MonitorOptions& options, const std::string& robot_id) {
  fs::create_directories(options.out_dir);
  MonitorConfig config;
  config.robot_id = robot_id;
  config.team = options.team;
  config.log_path = (fs::path(options.out_dir) / "log.jsonl").string();
  return config;
}

}  // namespace

MonitorService::MonitorService(dds::Participant& participant, const MonitorOptions& options,
                               const FieldMap& field, const std::string& robot_id, int domain)
    : options_(options),
      field_(field.dimensions()),
      config_(monitor_config(options, robot_id)),
      view_(stdout, robot_id),
      app_(participant, config_) {
  report_path_ = (fs::path(options.out_dir) / "report.json").string();
  log_path_ = config_.log_path;
  figure_path_ = (fs::path(options.out_dir) / "trajectory.png").string();
  spdlog::info("monitoring '{}' on domain {}, recording to {}", robot_id, domain, log_path_);
  if (!options.no_mcap) {
    const std::string mcap =
        options.mcap_path.empty() ? (fs::path(options.out_dir) / "run.mcap").string() : options.mcap_path;
    recorder_ = std::make_unique<dds::McapRecorder>(participant, mcap, config_.team);
    spdlog::info("recording every topic to {}", mcap);
  }
  if (!config_.team.empty())
    spdlog::info("watching team '{}' on team/pose ({})", config_.team, dds::team_partition(config_.team));
  if (!options.http.empty() || !options.foxglove.empty()) {
    WebViewConfig web;
    // Both checked by main's option validators.
    if (!options.http.empty()) web.page = web::parse_http_address(options.http);
    if (!options.foxglove.empty()) web.foxglove = web::parse_http_address(options.foxglove);
    web.robot_id = robot_id;
    web.team = config_.team;
    web_ = std::make_unique<WebView>(&participant, field, web);
  }
}

bool MonitorService::tick() {
  const double now = dds::now_seconds();
  app_.sample_team(now);
  if (!options_.no_live) view_.update(app_.counters(), now);
  return true;
}

void MonitorService::stop() {
  app_.close_log();
  const double end = dds::now_seconds();
  app_.sample_team(end);  // the newest team/pose of each robot as the reader holds it at the end
  const MonitorSnapshot snapshot = app_.snapshot();
  const nlohmann::json report = make_report(snapshot, end);
  write_report(report_path_, report);
  if (!write_trajectory_figure(figure_path_, field_, snapshot, config_.robot_id))
    spdlog::warn("cannot write {}", figure_path_);
  std::printf(
      "ilm-monitor: %lld fused states vs ground truth: position RMSE %.3f m (max %.3f m), heading RMSE "
      "%.2f "
      "deg; latency p50 %.1f ms p99 %.1f ms\n  report %s\n  log %s\n  figure %s\n",
      static_cast<long long>(report["matched_states"].get<long>()), report["position_rmse_m"].get<double>(),
      report["max_position_error_m"].get<double>(), report["orientation_rmse_deg"].get<double>(),
      report["latency_ms"]["p50"].get<double>(), report["latency_ms"]["p99"].get<double>(),
      report_path_.c_str(), log_path_.c_str(), figure_path_.c_str());
  const auto figure3 = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
  if (!config_.team.empty())
    for (const auto& [robot, r] : report["team"]["robots"].items())
      std::printf("  team %s/%s: %lld team/pose vs ground truth, position RMSE %.3f m, latest age %.3f s\n",
                  config_.team.c_str(), robot.c_str(), static_cast<long long>(r["matched_poses"].get<long>()),
                  figure3(r["position_rmse_m"]), figure3(r["latest_age_s"]));
  if (recorder_) {
    try {
      recorder_->close();
      std::printf("  mcap %s (%llu messages)\n", recorder_->path().c_str(), recorder_->recorded());
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
    }
  }
  std::fflush(stdout);
}

}  // namespace ilm
