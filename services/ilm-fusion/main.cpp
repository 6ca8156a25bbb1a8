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
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fusion_app.hpp"
#include "ilm/config/localizer_config.hpp"
#include "ilm/core/teammate_table.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/participant.hpp"
#include "ilm/dds/shutdown.hpp"
#include "state_file.hpp"
#include "team_sharing.hpp"

namespace {

/// The checkpoint a killed instance left, when it is of this robot and at most `max_age` old.
std::optional<ilm::FusionCheckpoint> load_recent_checkpoint(const std::string& path, double max_age) {
  if (path.empty()) return std::nullopt;
  std::string error;
  std::optional<ilm::FusionCheckpoint> checkpoint = ilm::read_checkpoint(path, error);
  if (!error.empty()) spdlog::warn("{}: ignored", error);
  if (!checkpoint) return std::nullopt;
  const double age = ilm::dds::now_seconds() - checkpoint->written_at;
  if (age > max_age || age < -1.0) {
    spdlog::info("{}: checkpoint {:.1f} s old, not resumed from", path, age);
    return std::nullopt;
  }
  return checkpoint;
}

void save_checkpoint(const std::string& path, const std::optional<ilm::FusionCheckpoint>& checkpoint) {
  if (path.empty() || !checkpoint) return;
  std::string error;
  static bool warned = false;  // a read-only directory: say it once, keep fusing
  if (!ilm::write_checkpoint(path, *checkpoint, error) && !warned) {
    spdlog::warn("{}; a restart will not resume from this instance's state", error);
    warned = true;
  }
}

}  // namespace

namespace {

/// "running", and with team sharing the teammates this robot holds with their ages.
std::string running_detail(std::optional<ilm::TeamSharing>& team_sharing) {
  if (!team_sharing) return "running";
  std::string detail = "running; teammates:";
  const std::vector<ilm::Teammate> mates = team_sharing->teammates();
  if (mates.empty()) detail += " none";
  for (const ilm::Teammate& mate : mates)
    detail += " " + mate.sample.robot_id + " " + std::to_string(static_cast<int>(mate.age * 1000.0)) + " ms";
  constexpr std::size_t kMaxDetail = 250;  // health.detail is a string<256>
  if (detail.size() > kMaxDetail) detail = detail.substr(0, kMaxDetail - 3) + "...";
  return detail;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ilm;
  ilm::dds::ShutdownSignal shutdown;  // before any thread exists
  CLI::App cli{"ILM fusion: odometry + pose_estimate -> fused_state over DDS."};
  int domain = 0;
  double duration = 0.0;
  std::string config_path, profiles = ilm::dds::default_profiles_path();
  FusionAppConfig app_config;
  cli.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->envname("ILM_DDS_DOMAIN");
  cli.add_option("--robot-id", app_config.robot_id, "robot whose samples to fuse")->envname("ILM_ROBOT_ID");
  cli.add_option("--config", config_path,
                 "localizer YAML (config/localizer/ilm.yaml: `fusion.filter`, `ekf:`); default built-in");
  cli.add_option("--dds-profiles", profiles, "Fast DDS XML profiles (default: loopback only)")
      ->envname("ILM_DDS_PROFILES");
  cli.add_option("--buffer-seconds", app_config.buffer_seconds,
                 "odometry history [s] for replaying late pose estimates")
      ->check(CLI::Range(0.05, 30.0));
  std::string state_file = "default";
  double state_max_age = 10.0;
  cli.add_option("--state-file", state_file,
                 "checkpoint of the fused state for a restart after a crash ('default': "
                 "$XDG_RUNTIME_DIR or /tmp/ilm-fusion-<robot>-domain<N>.json; '': none)");
  cli.add_option("--state-max-age", state_max_age, "[s] an older checkpoint is ignored")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--duration", duration, "stop after S seconds (0: run until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--process-name", app_config.process_name, "name in health.process (one per robot)")
      ->capture_default_str();
  // Team sharing (tracker issue 7): team/pose in the DDS partition team_<team>; every robot of a
  // team must use the same name (and the security permissions grant that partition).
  std::string team = "team1";
  double team_rate = 10.0;
  cli.add_option("--team", team, "team whose team/pose partition (team_<NAME>) to publish in")
      ->capture_default_str()
      ->envname("ILM_TEAM");
  cli.add_option("--team-rate", team_rate, "team/pose publications per second (0: do not share)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  CLI11_PARSE(cli, argc, argv);
  spdlog::set_default_logger(spdlog::stderr_color_mt(app_config.process_name));

  try {
    if (team_rate > 0.0 && !valid_team_name(team))
      throw std::invalid_argument("--team '" + team + "': expected 1 to 32 characters of A-Z a-z 0-9 _ -");
    const LocalizerConfig config =
        config_path.empty() ? LocalizerConfig{} : load_localizer_config(config_path);
    if (state_file == "default") state_file = default_checkpoint_path(app_config.robot_id, domain);
    const std::optional<FusionCheckpoint> checkpoint = load_recent_checkpoint(state_file, state_max_age);
    ilm::dds::Participant participant(domain, profiles, app_config.process_name);
    FusionApp app(participant, config, app_config, checkpoint,
                  checkpoint ? ilm::dds::now_seconds() - checkpoint->written_at : 0.0);
    // A previous instance's last fused_state, if its writer still holds one, arrives once the two
    // participants have discovered each other (each newer one replaces it): within 5 ms when the
    // first announcements meet, else at the other's next periodic announcement, 0.5 s apart in
    // config/dds/loopback.xml (measured: 16 restarts, idle and beside two busy tests, matched at
    // 5 ms or 490-518 ms). So the window stays open 1 s, twice that period; longer, up to 2 s,
    // only while such a writer is matched but its sample or this process's odometry is not here
    // yet. (At 0.5 s the window closed before a late match about half the time.)
    const auto resume_start = std::chrono::steady_clock::now();
    bool stop_early = false;
    while (!(stop_early = shutdown.wait_for(std::chrono::milliseconds(50)))) {
      const auto waited = std::chrono::steady_clock::now() - resume_start;
      if (waited >= std::chrono::seconds(2) ||
          (waited >= std::chrono::seconds(1) && !app.previous_state_pending()))
        break;
    }
    app.close_resume_window();
    // After the app (destroyed first: its thread reads the app's state).
    std::optional<TeamSharing> team_sharing;
    if (team_rate > 0.0) {
      team_sharing.emplace(participant, team, app_config.robot_id, team_rate,
                           [&app] { return app.team_state(); });
      spdlog::info("sharing team/pose in partition {} at {} Hz", ilm::dds::team_partition(team), team_rate);
    }
    spdlog::info("fusing odometry and pose estimates of '{}' on domain {} with the {} filter{}",
                 app_config.robot_id, domain, to_string(config.fusion.filter),
                 app.resumed() ? ", resumed from the previous fused state" : "");
    const auto start = std::chrono::steady_clock::now();
    app.publish_health(msg::HEALTH_OK, "running");
    // Checkpoint 10 times a second (a restart then misses at most 0.1 s of fusion on top of its
    // own start-up), health once a second, and at once when odometry goes missing or the state
    // is certain again.
    bool degraded = false;
    for (int tick = 1; !stop_early && !shutdown.wait_for(std::chrono::milliseconds(100)); ++tick) {
      save_checkpoint(state_file, app.checkpoint());
      const std::optional<std::string> problem = app.odometry_problem();
      if (problem && (!degraded || tick % 10 == 0))
        app.publish_health(msg::HEALTH_DEGRADED, *problem + "; " + running_detail(team_sharing));
      else if (!problem && (degraded || tick % 10 == 0))
        app.publish_health(msg::HEALTH_OK, running_detail(team_sharing));
      degraded = problem.has_value();
      if (duration > 0.0 &&
          std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(duration))
        break;
    }
    app.publish_health(msg::HEALTH_STOPPING, "stopping");
    // A clean stop ends the run: the next start is a new one, not a resume.
    if (!state_file.empty()) std::remove(state_file.c_str());
    spdlog::info("stopping after {} fused states", app.published());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
