#pragma once
// A real process for integration tests: started with posix_spawn, stopped with a signal, reaped
// with a timeout, and killed for sure when the test ends (also when it fails).

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "wait_until.hpp"

extern char** environ;

namespace ilm::test {

/// Path of a service executable of this build: services/<name>/<name>.
inline std::string service_binary(const std::string& name) {
  return std::string(ILM_SERVICES_BUILD_DIR) + "/" + name + "/" + name;
}

/// Path of a tool of this build: tools/<name>.
inline std::string tool_binary(const std::string& name) {
  return std::string(ILM_SERVICES_BUILD_DIR) + "/../tools/" + name;
}

/// Runs `binary` with `args` (one shell word list) to its end: its exit code (-1: it did not exit)
/// and what it wrote to standard error and output.
inline std::pair<int, std::string> run_capture(const std::string& binary, const std::string& args) {
  FILE* pipe = popen((binary + " " + args + " 2>&1").c_str(), "r");
  std::string output;
  char buffer[512];
  while (pipe && fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = pipe ? pclose(pipe) : -1;
  return {status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

/// What is wrong with a status of ChildProcess::wait_for_exit for a process that should have ended
/// by itself with 0: "" when nothing is, else what happened (for a test's message).
inline std::string exit_problem(const std::optional<int>& status) {
  if (!status) return "did not stop in time";
  if (!WIFEXITED(*status)) return "ended by signal " + std::to_string(WTERMSIG(*status));
  return WEXITSTATUS(*status) == 0 ? "" : "exited with " + std::to_string(WEXITSTATUS(*status));
}

class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& argv) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    if (posix_spawn(&pid_, args[0], nullptr, nullptr, args.data(), environ) != 0)
      throw std::runtime_error("cannot start " + argv[0]);
  }
  /// Asks the process to stop (SIGTERM), and kills it after 2 s if it has not.
  ~ChildProcess() {
    if (!running()) return;
    ::kill(pid_, SIGTERM);
    if (wait_for_exit(std::chrono::milliseconds(2000))) return;
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  void signal(int sig) const {
    if (!exit_status_) ::kill(pid_, sig);
  }
  bool running() {
    poll();
    return !exit_status_;
  }
  /// The exit status (as from waitpid) once the process ended within `timeout`.
  std::optional<int> wait_for_exit(std::chrono::milliseconds timeout) {
    wait_until([this] { return !running(); }, timeout);
    return exit_status_;
  }

 private:
  void poll() {
    if (exit_status_) return;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) exit_status_ = status;
  }

  pid_t pid_ = -1;
  std::optional<int> exit_status_;
};

}  // namespace ilm::test
