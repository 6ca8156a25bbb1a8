#include "fusion_service.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <vector>

#include "ilm/core/team/teammate_table.hpp"
#include "ilm/dds/convert.hpp"

namespace ilm {

std::optional<FusionCheckpoint> load_recent_checkpoint(const std::string& path, double max_age) {
  if (path.empty()) return std::nullopt;
  std::string error;
  std::optional<FusionCheckpoint> checkpoint = read_checkpoint(path, error);
  if (!error.empty()) spdlog::warn("{}: ignored", error);
  if (!checkpoint) return std::nullopt;
  const double age = dds::now_seconds() - checkpoint->written_at;
  if (age > max_age || age < -1.0) {
    spdlog::info("{}: checkpoint {:.1f} s old, not resumed from", path, age);
    return std::nullopt;
  }
  return checkpoint;
}

FusionService::FusionService(dds::Participant& participant, const LocalizerConfig& config,
                             const FusionOptions& options, const std::optional<FusionCheckpoint>& checkpoint,
                             int domain)
    : options_(options),
      participant_(participant),
      filter_name_(to_string(config.fusion.filter)),
      domain_(domain),
      app_(participant, config, options.app, checkpoint,
           checkpoint ? dds::now_seconds() - checkpoint->written_at : 0.0) {}

void FusionService::start(dds::ShutdownSignal& shutdown) {
  const auto resume_start = std::chrono::steady_clock::now();
  while (!shutdown.wait_for(std::chrono::milliseconds(50))) {
    const auto waited = std::chrono::steady_clock::now() - resume_start;
    if (waited >= std::chrono::seconds(2) ||
        (waited >= std::chrono::seconds(1) && !app_.previous_state_pending()))
      break;
  }
  app_.close_resume_window();
  const std::string& robot = options_.app.robot_id;
  if (options_.team_rate > 0.0) {
    team_sharing_.emplace(participant_, options_.team, robot, options_.team_rate,
                          [this] { return app_.team_state(); });
    spdlog::info("sharing team/pose in partition {} at {} Hz", dds::team_partition(options_.team),
                 options_.team_rate);
  }
  spdlog::info("fusing odometry and pose estimates of '{}' on domain {} with the {} filter{}", robot, domain_,
               filter_name_, app_.resumed() ? ", resumed from the previous fused state" : "");
}

bool FusionService::tick() {
  save_checkpoint();
  if (app_.odometry_problem().has_value() != degraded_) publish_health();  // at once on a change
  return true;
}

void FusionService::publish_health() {
  const std::optional<std::string> problem = app_.odometry_problem();
  degraded_ = problem.has_value();
  if (problem)
    app_.publish_health(msg::HEALTH_DEGRADED, *problem + "; " + running_detail());
  else
    app_.publish_health(msg::HEALTH_OK, running_detail());
}

std::string FusionService::running_detail() {
  if (!team_sharing_) return "running";
  std::string detail = "running; teammates:";
  const std::vector<Teammate> mates = team_sharing_->teammates();
  if (mates.empty()) detail += " none";
  for (const Teammate& mate : mates)
    detail += " " + mate.sample.robot_id + " " + std::to_string(static_cast<int>(mate.age * 1000.0)) + " ms";
  constexpr std::size_t kMaxDetail = 250;  // well within health.detail (a string<512>)
  if (detail.size() > kMaxDetail) detail = detail.substr(0, kMaxDetail - 3) + "...";
  return detail;
}

void FusionService::save_checkpoint() {
  const std::optional<FusionCheckpoint> checkpoint = app_.checkpoint();
  if (options_.state_file.empty() || !checkpoint) return;
  std::string error;
  if (!write_checkpoint(options_.state_file, *checkpoint, error) && !warned_unwritable_) {
    // A read-only directory: say it once, keep fusing.
    spdlog::warn("{}; a restart will not resume from this instance's state", error);
    warned_unwritable_ = true;
  }
}

void FusionService::stop() {
  app_.publish_health(msg::HEALTH_STOPPING, "stopping");
  // A clean stop ends the run: the next start is a new one, not a resume.
  if (!options_.state_file.empty()) std::remove(options_.state_file.c_str());
  spdlog::info("stopping after {} fused states", app_.published());
}

}  // namespace ilm
