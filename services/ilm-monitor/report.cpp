#include "report.hpp"

#include <cstdio>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "recovery_report.hpp"

namespace ilm {
namespace {

double rate(unsigned long long first, unsigned long long last, double seconds) {
  return seconds > 0.0 && last >= first ? static_cast<double>(last - first) / seconds : 0.0;
}

/// null for an empty optional.
nlohmann::json value_or_null(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

/// The team block: per robot the accuracy of its team/pose against its ground
/// truth, the age of its newest team/pose as the bench monitor's reader holds it (latest_age_s,
/// max_age_s), and the robot's own view of its teammates as its fusion reports it in team/pose
/// (teammates_held, oldest_teammate_age_s: the age of the oldest teammate pose the robot holds).
nlohmann::json team_report(const MonitorSnapshot& snapshot) {
  using nlohmann::json;
  if (snapshot.team.empty()) return nullptr;
  json robots = json::object();
  for (const auto& [robot, track] : snapshot.team_robots) {
    std::optional<double> latest_age;
    for (const Teammate& mate : snapshot.teammates)
      if (mate.sample.robot_id == robot) latest_age = mate.age;
    const AccuracyStats& a = track.accuracy;
    const bool matched = a.count() > 0;
    json entry = {{"position_rmse_m", matched ? json(a.position_rmse()) : json(nullptr)},
                  {"orientation_rmse_deg", matched ? json(a.heading_rmse() * 180.0 / M_PI) : json(nullptr)},
                  {"max_position_error_m", matched ? json(a.max_position()) : json(nullptr)},
                  {"matched_poses", a.count()},
                  {"unmatched_poses", track.unmatched},
                  {"poses", track.poses},
                  {"latest_age_s", value_or_null(latest_age)},
                  {"max_age_s", value_or_null(track.max_age_s)},
                  {"max_polled_age_s", value_or_null(track.max_polled_age_s)}};
    entry["localized"] = track.newest && track.newest->localized;
    entry["active_solver"] = track.newest ? track.newest->active_solver : std::string();
    entry["quality"] = track.newest ? track.newest->quality : 0.0;
    entry["teammates_held"] = track.newest ? track.newest->teammates : 0;
    entry["oldest_teammate_age_s"] = track.newest ? track.newest->oldest_teammate_age : 0.0;
    entry["max_teammates_held"] = track.max_teammates_held;
    entry["max_oldest_teammate_age_s"] = track.max_oldest_teammate_age_s;
    robots[robot] = entry;
  }
  return {{"name", snapshot.team}, {"robots", robots}};
}

}  // namespace

const char* state_name(msg::HealthState state) {
  switch (state) {
    case msg::HEALTH_STARTING:
      return "starting";
    case msg::HEALTH_OK:
      return "ok";
    case msg::HEALTH_DEGRADED:
      return "degraded";
    case msg::HEALTH_ERROR:
      return "error";
    case msg::HEALTH_STOPPING:
      return "stopping";
  }
  return "unknown";
}

nlohmann::json make_report(const MonitorSnapshot& snapshot, double now) {
  using nlohmann::json;
  const AccuracyStats accuracy = snapshot.stats.accuracy();
  const PercentileSummary latency = snapshot.stats.latency_s(), solve = snapshot.stats.solve_time_us();
  json report;
  report["matched_states"] = accuracy.count();
  report["position_rmse_m"] = accuracy.position_rmse();
  report["orientation_rmse_deg"] = accuracy.heading_rmse() * 180.0 / M_PI;
  report["max_position_error_m"] = accuracy.max_position();
  report["latency_ms"] = {{"p50", latency.p50 * 1e3},
                          {"p99", latency.p99 * 1e3},
                          {"max", latency.max * 1e3},
                          {"frames", latency.count},
                          {"frames_not_fused", snapshot.stats.unfused_frames()}};
  // To fusion's write of that state (its source timestamp): the latency of the localization
  // itself, without the last hop to this reader.
  const PercentileSummary published = snapshot.stats.published_latency_s();
  // From the camera's sample's write to the fused state's: the localization's own share.
  const PercentileSummary pipeline = snapshot.stats.pipeline_latency_s();
  report["latency_pipeline_ms"] = {{"p50", pipeline.p50 * 1e3},
                                   {"p99", pipeline.p99 * 1e3},
                                   {"max", pipeline.max * 1e3},
                                   {"frames", pipeline.count}};
  report["latency_to_published_ms"] = {{"p50", published.p50 * 1e3},
                                       {"p99", published.p99 * 1e3},
                                       {"max", published.max * 1e3},
                                       {"frames", published.count}};
  // Where the latency goes: the same frames' landmarks and pose_estimate samples at the monitor.
  const PercentileSummary to_detections = snapshot.stats.detections_latency_s(),
                          to_landmarks = snapshot.stats.landmarks_latency_s(),
                          to_estimate = snapshot.stats.estimate_latency_s();
  report["latency_breakdown_ms"] = {
      {"detections", {{"p50", to_detections.p50 * 1e3}, {"p99", to_detections.p99 * 1e3}}},
      {"landmarks", {{"p50", to_landmarks.p50 * 1e3}, {"p99", to_landmarks.p99 * 1e3}}},
      {"pose_estimate", {{"p50", to_estimate.p50 * 1e3}, {"p99", to_estimate.p99 * 1e3}}},
      {"fused_state", {{"p50", latency.p50 * 1e3}, {"p99", latency.p99 * 1e3}}}};
  // The same by the writers' clocks (source timestamps): where the time goes without the hops to
  // the monitor, each stage's write after the observation.
  const auto written = [&](RunStatistics::Stage stage) {
    const PercentileSummary w = snapshot.stats.write_latency_s(stage);
    return json{{"p50", w.p50 * 1e3}, {"p99", w.p99 * 1e3}};
  };
  report["latency_breakdown_written_ms"] = {
      {"detections", written(RunStatistics::Stage::kDetections)},
      {"landmarks", written(RunStatistics::Stage::kLandmarks)},
      {"pose_estimate", written(RunStatistics::Stage::kEstimate)},
      {"fused_state", {{"p50", published.p50 * 1e3}, {"p99", published.p99 * 1e3}}}};
  report["solver_time_us"] = {{"p50", solve.p50}, {"p99", solve.p99}, {"estimates", solve.count}};
  report["counts"] = snapshot.counts;
  unsigned long long lost_total = 0;
  for (const auto& [topic, n] : snapshot.lost) lost_total += n;
  report["lost_reliable_samples"] = lost_total;
  report["lost_reliable_samples_by_topic"] = snapshot.lost;
  report["fused_max_gap_ms"] = snapshot.stats.max_fused_gap_s() * 1e3;
  // Hot swap between solvers, from the pose_estimate arrivals at the monitor.
  json changes = json::array();
  for (const PoseSourceChange& change : snapshot.source_changes)
    changes.push_back({{"time", change.time}, {"solver", change.solver}, {"gap_ms", change.gap_s * 1e3}});
  report["pose_source_changes"] = changes;
  report["failover_gap_ms"] = snapshot.max_estimate_gap_s * 1e3;
  report["malformed_samples"] = snapshot.malformed;
  // Best-effort loss on the way to the monitor (a lossy link), from gaps in frame_id.
  report["missed_frames"] = {{"detections", snapshot.detections_gaps.missed()},
                             {"landmarks", snapshot.landmarks_gaps.missed()},
                             {"landmarks_fraction", snapshot.landmarks_gaps.missed_fraction()}};
  report["recorded"] = {{"frames", snapshot.recorded_frames}, {"odometry", snapshot.recorded_odometry}};
  json processes = json::object();
  for (const auto& [name, p] : snapshot.processes) {
    const double span = p.last_stamp - p.first_stamp;
    processes[name] = {{"alive", now - p.last_stamp < kAliveSeconds},
                       {"state", state_name(p.state)},
                       {"detail", p.detail},
                       {"received", p.received},
                       {"published", p.published},
                       {"dropped", p.dropped},
                       {"received_per_s", rate(p.first_received, p.received, span)},
                       {"published_per_s", rate(p.first_published, p.published, span)},
                       {"dropped_per_s", rate(p.first_dropped, p.dropped, span)}};
  }
  report["processes"] = processes;
  json game_states = json::array();
  for (const GameStateChange& g : snapshot.game_states)
    game_states.push_back({{"time", g.time},
                           {"state", g.state},
                           {"phase", g.phase},
                           {"first_half", g.first_half},
                           {"penalty", g.penalty},
                           {"penalized", g.penalized},
                           {"gamecontroller_alive", g.alive},
                           {"score", {g.own_score, g.opponent_score}}});
  report["game_states"] = game_states;
  report["recoveries"] = recoveries_report(snapshot);
  report["team"] = team_report(snapshot);
  report["error_series"] = snapshot.errors.to_json();
  return report;
}

void write_report(const std::string& path, const nlohmann::json& report) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    // NaN cannot occur in the statistics (non-finite samples are rejected), but dump() would
    // throw on invalid UTF-8 in a process's detail string: replace it instead.
    out << report.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot write " + path);
}

}  // namespace ilm
