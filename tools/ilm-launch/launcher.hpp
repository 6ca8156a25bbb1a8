#pragma once
// ilm-launch's supervision loop: start the deployment's processes, copy their output, restart
// the ones whose policy says so, stop everything on Ctrl-C / SIGTERM or after the duration, and
// report whether a process ended that the deployment did not expect to end.

#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ilm/config/deploy_config.hpp"
#include "ilm/dds/shutdown.hpp"
#include "supervised_process.hpp"

namespace ilm::launch {

struct LaunchOptions {
  int domain = 0;
  double duration = 0.0;            ///< [s] 0 = until a signal
  std::filesystem::path out_dir;    ///< the run's folder (logs, report, figures)
  std::filesystem::path build_dir;  ///< where services/<name>/<name> and tools/<name> live
};

/// Where `command` is in a build tree, relative to it: services/<command>/<command> or
/// tools/<command>; nothing when it is neither.
std::optional<std::filesystem::path> executable_in_build(const std::filesystem::path& build_dir,
                                                         const std::string& command);

class Launcher {
 public:
  /// Starts the deployment's processes with launch: true (the others are there for their units).
  Launcher(DeployConfig deployment, LaunchOptions options);
  /// Runs until the duration, a signal, or a failure; returns the process exit code (0 or 1).
  int run(dds::ShutdownSignal& shutdown);

 private:
  std::string resolve(const std::string& command) const;
  std::vector<std::string> argv_of(const ProcessSpec& spec) const;
  /// The environment entries a process gets on top of the launcher's (DDS-Security identity).
  std::vector<std::string> environment_of(const ProcessSpec& spec) const;
  void say(const std::string& line);
  /// Checks every child once; false when one failed for good.
  bool supervise();
  void stop_all();

  DeployConfig deployment_;
  LaunchOptions options_;
  Console console_;
  std::vector<std::unique_ptr<SupervisedProcess>> children_;
  std::vector<bool> finished_;  // ended as the deployment allows (may_exit with status 0)
  std::string failure_;
};

}  // namespace ilm::launch
