#pragma once
// ilm-fusion as a service of the shared skeleton (ilm/dds/service.hpp): the app, its resume
// window at the start, the checkpoint file written 10 times a second (a restart then misses at
// most 0.1 s of fusion on top of its own start-up), team/pose sharing, and `health` once a second
// and at once when odometry goes missing or the state is certain again.

#include <chrono>
#include <optional>
#include <string>

#include "fusion_app.hpp"
#include "ilm/dds/service.hpp"
#include "state_file.hpp"
#include "team_sharing.hpp"

namespace ilm {

/// ilm-fusion's own options, beside the shared ones.
struct FusionOptions {
  std::string config_path;  ///< localizer YAML; empty: built-in
  FusionAppConfig app;
  std::string state_file = "default";  ///< 'default': default_checkpoint_path(); '': none
  double state_max_age = 10.0;         ///< [s] an older checkpoint is ignored
  std::string team = "team1";
  double team_rate = 10.0;  ///< [Hz] team/pose; 0: do not share
};

/// The checkpoint a killed instance left at `path`, when it is at most `max_age` [s] old.
std::optional<FusionCheckpoint> load_recent_checkpoint(const std::string& path, double max_age);

class FusionService : public dds::ServiceApplication {
 public:
  /// `options.state_file` resolved (no 'default'); `checkpoint` as load_recent_checkpoint() gave it.
  FusionService(dds::Participant& participant, const LocalizerConfig& config, const FusionOptions& options,
                const std::optional<FusionCheckpoint>& checkpoint, int domain);
  void stop() override;

 private:
  /// The resume window: a previous instance's last fused_state, if its writer still holds one,
  /// arrives once the two participants have discovered each other, at the latest at the other's
  /// next periodic announcement (config/dds/loopback.xml's announcement period). So the window
  /// stays open twice that period, and up to twice as long again only while such a writer is
  /// matched but its sample or this process's odometry is not here yet.
  void start(dds::ShutdownSignal& shutdown) override;
  std::chrono::milliseconds tick_period() const override { return std::chrono::milliseconds(100); }
  bool tick() override;
  void publish_health() override;
  /// "running", and with team sharing the teammates this robot holds with their ages.
  std::string running_detail();
  void save_checkpoint();

  FusionOptions options_;
  dds::Participant& participant_;
  std::string filter_name_;
  int domain_;
  bool degraded_ = false;
  bool warned_unwritable_ = false;
  FusionApp app_;
  std::optional<TeamSharing> team_sharing_;  // after the app: its thread reads the app's state
};

}  // namespace ilm
