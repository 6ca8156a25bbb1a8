#pragma once
// One child of ilm-launch: started with posix_spawn in its own process group, its standard output
// and error read line by line on a thread, prefixed with its name on the launcher's output and
// copied to <run dir>/<name>.log. The process with the terminal (`terminal: true`), when the
// launcher's output is one, writes to a pseudo-terminal of its own instead of a pipe: what it
// draws there is kept at the bottom of the launcher's screen (console.hpp), and its log gets it as
// plain lines.

#include <sys/types.h>

#include <fstream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "console.hpp"

namespace ilm::launch {

class SupervisedProcess {
 public:
  /// `environment`: "NAME=value" entries set on top of the launcher's own environment.
  /// `terminal`: give it a pseudo-terminal when `console` is a terminal.
  SupervisedProcess(std::string name, std::vector<std::string> argv, const std::string& log_path,
                    Console& console, std::vector<std::string> environment = {}, bool terminal = false);
  ~SupervisedProcess();
  SupervisedProcess(const SupervisedProcess&) = delete;
  SupervisedProcess& operator=(const SupervisedProcess&) = delete;

  /// Starts (or restarts) the process. Throws std::runtime_error when it cannot be started.
  void start();
  /// The wait status once the process has ended (non-blocking).
  std::optional<int> poll();
  void signal(int sig) const;
  bool running() const { return pid_ > 0 && !status_; }
  const std::string& name() const { return name_; }
  int starts() const { return starts_; }

 private:
  void pump_output(int fd);
  void pump_terminal(int fd);
  /// A pseudo-terminal of the launcher's terminal's size: (master, slave).
  std::pair<int, int> open_terminal() const;

  std::string name_;
  std::vector<std::string> argv_;
  std::vector<std::string> environment_;  ///< the launcher's, overridden by the extra entries
  std::ofstream log_;
  Console& console_;
  bool terminal_;
  pid_t pid_ = -1;
  std::optional<int> status_;
  int starts_ = 0;
  std::thread reader_;
};

/// "exited with status 3", "killed by signal 9 (Killed)".
std::string describe_status(int wait_status);

}  // namespace ilm::launch
