#pragma once
// The simulated pipeline's processes started one by one (not through ilm-launch), so that a test
// can choose their order, kill one and start it again; and an observer that collects what a test
// asserts on: ground truth, fused states, pose estimates and every process's health.
//
// The command lines are the deployments' (config/deploy/<name>.yaml, read with the loader
// ilm-launch uses): a process added to a deployment, or an argument changed, is the tests' too.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "child_process.hpp"
#include "ilm/config/deploy_config.hpp"
#include "ilm/core/evaluation/accuracy.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm::test {

inline std::string source_path(const std::string& relative) {
  return std::string(ILM_SOURCE_DIR) + "/" + relative;
}

/// config/deploy/<name>.yaml, read once per test program.
inline const DeployConfig& deployment(const std::string& name) {
  static std::map<std::string, DeployConfig> loaded;
  auto it = loaded.find(name);
  if (it == loaded.end())
    it = loaded.emplace(name, load_deploy_config(source_path("config/deploy/" + name + ".yaml"))).first;
  return it->second;
}

/// The processes of a deployment that ilm-launch starts, by name, in its start order, but those
/// named in `except` (a test that starts its own monitor, or its producer after the consumers).
inline std::vector<std::string> deployment_processes(const std::string& name,
                                                     const std::set<std::string>& except = {}) {
  std::vector<std::string> names;
  for (const ProcessSpec& p : launched_processes(deployment(name)))
    if (!except.count(p.name)) names.push_back(p.name);
  return names;
}

/// Process `process` of a deployment as ilm-launch starts it on `domain` (and, with pass_out_dir,
/// `out_dir`), with its start delay left to the test: this build's executable, and every argument
/// that names a file of the repository made absolute, since ilm-launch runs its processes in the
/// repository root and the tests do not.
inline std::vector<std::string> command_of(const DeployConfig& d, const ProcessSpec& spec, int domain,
                                           const std::string& out_dir = "") {
  namespace fs = std::filesystem;
  const auto in_source = [](const std::string& arg) {
    const bool repository_file =
        arg.find('/') != std::string::npos && fs::path(arg).is_relative() && fs::exists(source_path(arg));
    return repository_file ? source_path(arg) : arg;
  };
  std::vector<std::string> argv{spec.command.find('/') != std::string::npos ? in_source(spec.command)
                                : fs::exists(service_binary(spec.command))  ? service_binary(spec.command)
                                                                            : tool_binary(spec.command)};
  for (const std::string& arg : launch_arguments(d, spec, domain, out_dir)) argv.push_back(in_source(arg));
  return argv;
}

/// The same for process `process` of config/deploy/<name>.yaml.
inline std::vector<std::string> deployment_command(const std::string& name, const std::string& process,
                                                   int domain, const std::string& out_dir = "") {
  const DeployConfig& d = deployment(name);
  for (const ProcessSpec& spec : launched_processes(d))
    if (spec.name == process) return command_of(d, spec, domain, out_dir);
  throw std::invalid_argument("config/deploy/" + name + ".yaml starts no process '" + process + "'");
}

/// What a test changes on a deployment's command line: fusion keeps its checkpoint in
/// `fusion_state_file` (empty: none), never in the per-user default file; the monitor draws no
/// live view (no terminal) and serves no page (its default port is one for the whole machine; a
/// test of the page gives it a port of its own: test_web_view).
inline std::vector<std::string> for_test(std::vector<std::string> argv, const std::string& command,
                                         const std::string& fusion_state_file) {
  if (command == "ilm-fusion") argv.insert(argv.end(), {"--state-file", fusion_state_file});
  if (command == kComposedProcessName) {  // the fusion component's options follow its name
    const auto fusion = std::find(argv.begin() + 1, argv.end(), "fusion");
    if (fusion != argv.end()) argv.insert(fusion + 1, {"--state-file", fusion_state_file});
  }
  if (command == "ilm-monitor") argv.insert(argv.end(), {"--no-live", "--no-http", "--no-foxglove"});
  return argv;
}

/// The ilm-node command line of deployment `name` composed (compose: true; docs/composition.md)
/// but for the processes named in `apart`, which keep running alone: its components' args as the
/// deployment gives them, fusion's checkpoint in `fusion_state_file`.
inline std::vector<std::string> composed_node_command(const std::string& name, int domain,
                                                      const std::string& fusion_state_file,
                                                      const std::set<std::string>& apart = {}) {
  DeployConfig d = deployment(name);
  for (ProcessSpec& p : d.processes)
    if (apart.count(p.name)) p.component.clear();
  d.compose = true;
  compose_components(d, source_path("config/deploy/" + name + ".yaml"));
  for (const ProcessSpec& spec : launched_processes(d))
    if (spec.name == kComposedProcessName)
      return for_test(command_of(d, spec, domain), spec.command, fusion_state_file);
  throw std::invalid_argument("config/deploy/" + name + ".yaml composes nothing");
}

/// Command line of process `name` of the sim deployment (config/deploy/sim.yaml) on `domain`.
inline std::vector<std::string> pipeline_command(const std::string& name, int domain,
                                                 const std::string& fusion_state_file = "") {
  const std::vector<std::string> argv = deployment_command("sim", name, domain);
  return for_test(argv, name, fusion_state_file);
}

/// Every process of deployment `name` (config/deploy/<name>.yaml), in its start order, with its
/// name: the monitor writing into `run_dir`, fusion's checkpoint in `fusion_state_file`.
inline std::vector<std::pair<std::string, std::vector<std::string>>> pipeline_commands(
    const std::string& name, int domain, const std::string& run_dir, const std::string& fusion_state_file) {
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  for (const ProcessSpec& spec : launched_processes(deployment(name)))
    out.emplace_back(spec.name, for_test(deployment_command(name, spec.name, domain, run_dir), spec.command,
                                         fusion_state_file));
  return out;
}

/// The same for the sim deployment (config/deploy/sim.yaml).
inline std::vector<std::pair<std::string, std::vector<std::string>>> sim_pipeline_commands(
    int domain, const std::string& run_dir, const std::string& fusion_state_file) {
  return pipeline_commands("sim", domain, run_dir, fusion_state_file);
}

/// A robot of the simulated team of config/deploy/sim_team.yaml on `domain`: the deployment's
/// <service>-<robot> entry (its --robot-id and process name, fusion sharing in team1, robot1..3
/// walking the rectangle, C and X with their own seeds and starts), fusion without a checkpoint.
inline std::vector<std::string> team_robot_command(const std::string& service, const std::string& robot,
                                                   int domain) {
  return for_test(deployment_command("sim_team", service + "-" + robot, domain), service,
                  /*fusion_state_file=*/"");
}

/// fused_state samples a test's reader keeps, so that it takes every state of a burst (a fusion
/// delayed by a loaded machine publishes several at once; the profile's reader keeps the newest).
inline constexpr int kEveryFusedState = 100;

inline std::int64_t stamp_ms(const msg::TimeStamp& stamp) {
  return std::llround(dds::to_seconds(stamp) * 1000.0);
}

/// Everything a robustness test looks at, collected on Fast DDS threads under one mutex.
class PipelineObserver {
 public:
  struct Fused {
    std::int64_t stamp_ms;
    Pose2 pose;
    bool localized;
    double arrival;  ///< [s] system clock
  };
  struct HealthSeen {
    msg::HealthState state;
    std::string detail;
    unsigned long long received, published, dropped;
  };

  explicit PipelineObserver(dds::Participant& participant)
      : truth_(participant, "sim/ground_truth",
               [this](const msg::GroundTruth& g, const dds::fdds::SampleInfo&) {
                 std::lock_guard<std::mutex> lock(mutex_);
                 truth_by_ms_[stamp_ms(g.stamp())] = dds::from_msg(g.pose());
               }),
        fused_(
            participant, "fused_state",
            [this](const msg::FusedState& f, const dds::fdds::SampleInfo&) {
              std::lock_guard<std::mutex> lock(mutex_);
              fused_states_.push_back(
                  {stamp_ms(f.stamp()), dds::from_msg(f.pose()), f.localized(), dds::now_seconds()});
            },
            dds::keeping(kEveryFusedState)),
        estimates_(participant, "pose_estimate",
                   [this](const msg::PoseEstimate&, const dds::fdds::SampleInfo&) {
                     std::lock_guard<std::mutex> lock(mutex_);
                     ++estimates_seen_;
                   }),
        health_(participant, "health", [this](const msg::Health& h, const dds::fdds::SampleInfo&) {
          std::lock_guard<std::mutex> lock(mutex_);
          health_by_process_[std::string(h.process())] =
              HealthSeen{h.state(), std::string(h.detail()), h.received(), h.published(), h.dropped()};
        }) {}

  std::vector<Fused> fused() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return fused_states_;
  }
  unsigned long long estimates() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return estimates_seen_;
  }
  std::map<std::string, HealthSeen> health() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return health_by_process_;
  }
  /// Localized fused states (from index `first` on) against the ground truth at the same stamp.
  AccuracyStats accuracy(std::size_t first = 0) const {
    std::lock_guard<std::mutex> lock(mutex_);
    AccuracyStats stats;
    for (std::size_t k = first; k < fused_states_.size(); ++k) {
      const Fused& f = fused_states_[k];
      const auto it = truth_by_ms_.find(f.stamp_ms);
      if (f.localized && it != truth_by_ms_.end()) stats.add(f.pose, it->second);
    }
    return stats;
  }
  bool localized() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return !fused_states_.empty() && fused_states_.back().localized;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::int64_t, Pose2> truth_by_ms_;
  std::vector<Fused> fused_states_;
  unsigned long long estimates_seen_ = 0;
  std::map<std::string, HealthSeen> health_by_process_;
  // Readers last: destroyed first, so no callback runs into destroyed members.
  dds::Reader<msg::GroundTruth, msg::GroundTruthPubSubType> truth_;
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused_;
  dds::Reader<msg::PoseEstimate, msg::PoseEstimatePubSubType> estimates_;
  dds::Reader<msg::Health, msg::HealthPubSubType> health_;
};

}  // namespace ilm::test
