#include "launcher.hpp"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace ilm::launch {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::optional<fs::path> executable_in_build(const fs::path& build_dir, const std::string& command) {
  for (const fs::path& candidate : {fs::path("services") / command / command, fs::path("tools") / command})
    if (access((build_dir / candidate).c_str(), X_OK) == 0) return candidate;
  return std::nullopt;
}

Launcher::Launcher(DeployConfig deployment, LaunchOptions options)
    : deployment_(std::move(deployment)),
      options_(std::move(options)),
      console_(std::cout, isatty(STDOUT_FILENO) != 0, STDOUT_FILENO) {
  deployment_.processes = launched_processes(deployment_);
}

std::string Launcher::resolve(const std::string& command) const {
  if (command.find('/') != std::string::npos) return fs::absolute(command).string();
  if (const auto in_build = executable_in_build(options_.build_dir, command))
    return (options_.build_dir / *in_build).string();
  if (const char* path = std::getenv("PATH")) {
    std::stringstream dirs(path);
    for (std::string dir; std::getline(dirs, dir, ':');)
      if (!dir.empty() && access((fs::path(dir) / command).c_str(), X_OK) == 0)
        return (fs::path(dir) / command).string();
  }
  throw std::runtime_error("process command '" + command + "' is neither a service or tool of " +
                           options_.build_dir.string() + " nor on PATH (build first: deploy/build.sh)");
}

std::vector<std::string> Launcher::argv_of(const ProcessSpec& spec) const {
  std::vector<std::string> argv{resolve(spec.command)};
  const std::vector<std::string> args =
      launch_arguments(deployment_, spec, options_.domain, options_.out_dir.string());
  argv.insert(argv.end(), args.begin(), args.end());
  // nice(1) sets the niceness before it execs the command, so every thread the process starts
  // (Fast DDS's receive and event threads too) runs at it; posix_spawn cannot set it. nice adds
  // to the launcher's own niceness, hence the difference. Without the privilege for a negative
  // value nice says so in the process's log and runs the command anyway.
  if (spec.nice) {
    errno = 0;
    const int own = getpriority(PRIO_PROCESS, 0);
    const int adjustment = errno == 0 ? *spec.nice - own : *spec.nice;
    if (adjustment != 0) argv.insert(argv.begin(), {"/usr/bin/nice", "-n", std::to_string(adjustment)});
  }
  return argv;
}

std::vector<std::string> Launcher::environment_of(const ProcessSpec& spec) const {
  // The member's identity and permissions (security_environment.hpp); paths absolute, since
  // the children's working directory is the repository root but a user's may not be.
  return security_environment(deployment_, spec, fs::current_path());
}

void Launcher::say(const std::string& line) {
  console_.line("[ilm-launch] " + line);
}

bool Launcher::supervise() {
  for (std::size_t i = 0; i < children_.size(); ++i) {
    if (finished_[i]) continue;
    SupervisedProcess& child = *children_[i];
    const std::optional<int> status = child.poll();
    if (!status) continue;
    const ProcessSpec& spec = deployment_.processes[i];
    if (spec.may_exit && WIFEXITED(*status) && WEXITSTATUS(*status) == 0) {
      finished_[i] = true;
      say(spec.name + " finished");
      continue;
    }
    if (spec.restart == RestartPolicy::OnFailure && child.starts() <= spec.max_restarts) {
      say(spec.name + " " + describe_status(*status) + "; restarting (" + std::to_string(child.starts()) +
          " of " + std::to_string(spec.max_restarts) + ")");
      child.start();
      continue;
    }
    failure_ = spec.name + " " + describe_status(*status);
    return false;
  }
  return true;
}

void Launcher::stop_all() {
  for (auto it = children_.rbegin(); it != children_.rend(); ++it) (*it)->signal(SIGTERM);
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  for (auto& child : children_) {
    while (child->running() && !child->poll() && Clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (child->running() && !child->poll()) {
      say(child->name() + " did not stop within 5 s of SIGTERM; killing it");
      child->signal(SIGKILL);
      if (failure_.empty()) failure_ = child->name() + " did not stop on SIGTERM";
    }
  }
}

int Launcher::run(dds::ShutdownSignal& shutdown) {
  if (deployment_.security.enabled && !fs::is_directory(deployment_.security.dir))
    throw std::runtime_error(
        "security.dir '" + deployment_.security.dir +
        "' is not a directory: create the team's files with deploy/security/make-certs.sh "
        "TEAM.yaml");
  fs::create_directories(options_.out_dir);
  for (const ProcessSpec& spec : deployment_.processes)
    children_.push_back(std::make_unique<SupervisedProcess>(
        spec.name, argv_of(spec), (options_.out_dir / (spec.name + ".log")).string(), console_,
        environment_of(spec), spec.terminal));
  finished_.assign(children_.size(), false);
  say("deployment '" + deployment_.name + "' on DDS domain " + std::to_string(options_.domain) +
      ", run folder " + options_.out_dir.string());

  const auto start = Clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  std::vector<bool> started(children_.size(), false);
  std::string reason = "every process finished";
  for (;;) {
    for (std::size_t i = 0; i < children_.size(); ++i)
      if (!started[i] && elapsed() >= deployment_.processes[i].start_delay) {
        children_[i]->start();
        started[i] = true;
      }
    if (shutdown.wait_for(std::chrono::milliseconds(50))) {
      reason = "interrupted";
      break;
    }
    if (options_.duration > 0.0 && elapsed() >= options_.duration) {
      reason = "duration reached";
      break;
    }
    if (!supervise()) {
      reason = "unexpected end of " + failure_;
      break;
    }
    bool all_done = true;
    for (std::size_t i = 0; i < children_.size(); ++i) all_done = all_done && started[i] && finished_[i];
    if (all_done) break;
  }
  console_.stop_frames();  // the last status stays on the screen, above the closing lines
  say("stopping (" + reason + ")");
  stop_all();
  if (!failure_.empty()) {
    say("FAILED: " + failure_);
    return 1;
  }
  say("done; logs in " + options_.out_dir.string());
  return 0;
}

}  // namespace ilm::launch
