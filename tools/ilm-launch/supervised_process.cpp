#include "supervised_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <tuple>

extern char** environ;

namespace ilm::launch {

SupervisedProcess::SupervisedProcess(std::string name, std::vector<std::string> argv,
                                     const std::string& log_path, Console& console,
                                     std::vector<std::string> environment, bool terminal)
    : name_(std::move(name)),
      argv_(std::move(argv)),
      log_(log_path, std::ios::app),
      console_(console),
      terminal_(terminal && console.terminal()) {
  const auto key = [](const std::string& entry) { return entry.substr(0, entry.find('=')); };
  for (char** entry = environ; *entry; ++entry) {
    const std::string inherited = *entry;
    const bool overridden =
        std::any_of(environment.begin(), environment.end(),
                    [&](const std::string& extra) { return key(extra) == key(inherited); });
    if (!overridden) environment_.push_back(inherited);
  }
  environment_.insert(environment_.end(), environment.begin(), environment.end());
}

SupervisedProcess::~SupervisedProcess() {
  if (running()) {
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  if (reader_.joinable()) reader_.join();
}

std::pair<int, int> SupervisedProcess::open_terminal() const {
  const int master = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  char slave_name[64];
  if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0 ||
      ptsname_r(master, slave_name, sizeof slave_name) != 0) {
    if (master >= 0) close(master);
    throw std::runtime_error(name_ + ": cannot open a pseudo-terminal: " + std::strerror(errno));
  }
  const int slave = open(slave_name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave < 0) {
    close(master);
    throw std::runtime_error(name_ + ": cannot open " + slave_name + ": " + std::strerror(errno));
  }
  // The launcher's terminal's size, so that the process cuts its lines to the screen it is on.
  if (winsize size{}; ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0) ioctl(master, TIOCSWINSZ, &size);
  return {master, slave};
}

void SupervisedProcess::start() {
  if (reader_.joinable()) reader_.join();  // the previous run's output is fully copied
  int pipe_fds[2];
  if (terminal_) {
    std::tie(pipe_fds[0], pipe_fds[1]) = open_terminal();
  } else if (pipe(pipe_fds) != 0) {
    throw std::runtime_error(name_ + ": cannot create a pipe");
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  // Its own process group, so a Ctrl-C on the terminal reaches the launcher only, which then stops
  // the children in order; and with the launcher's blocked signals unblocked again.
  posix_spawnattr_setpgroup(&attributes, 0);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK);
  std::vector<char*> args;
  for (auto& a : argv_) args.push_back(a.data());
  args.push_back(nullptr);
  std::vector<char*> env;
  for (auto& e : environment_) env.push_back(e.data());
  env.push_back(nullptr);
  const int error = posix_spawn(&pid_, args[0], &actions, &attributes, args.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  close(pipe_fds[1]);
  if (error != 0) {
    close(pipe_fds[0]);
    pid_ = -1;
    throw std::runtime_error(name_ + ": cannot start " + argv_[0] + ": " + std::strerror(error));
  }
  status_.reset();
  ++starts_;
  reader_ = std::thread([this, fd = pipe_fds[0]] { terminal_ ? pump_terminal(fd) : pump_output(fd); });
}

void SupervisedProcess::pump_output(int fd) {
  std::string pending;
  char buffer[4096];
  const auto emit = [&](const std::string& line) {
    console_.line('[' + name_ + "] " + line);
    log_ << line << '\n' << std::flush;
  };
  for (;;) {
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n <= 0) break;
    pending.append(buffer, static_cast<std::size_t>(n));
    for (std::size_t end; (end = pending.find('\n')) != std::string::npos; pending.erase(0, end + 1))
      emit(pending.substr(0, end));
  }
  if (!pending.empty()) emit(pending);
  close(fd);
}

void SupervisedProcess::pump_terminal(int fd) {
  TerminalOutput output(
      [this](const std::string& line) {
        console_.line('[' + name_ + "] " + line);
        log_ << without_escapes(line) << '\n' << std::flush;
      },
      [this, fd](const std::vector<std::string>& frame) {
        // A resized terminal: the process cuts its next frame to the new size.
        if (winsize size{}; ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0) ioctl(fd, TIOCSWINSZ, &size);
        console_.frame(frame);
        for (const std::string& line : frame) log_ << line << '\n';
        log_ << std::flush;
      });
  char buffer[4096];
  // EIO once the process and every child of it closed the pseudo-terminal: its end.
  for (ssize_t n; (n = read(fd, buffer, sizeof buffer)) > 0;)
    output.feed(buffer, static_cast<std::size_t>(n));
  output.finish();
  close(fd);
  console_.release_frame();  // its last frame stays on the screen
}

std::optional<int> SupervisedProcess::poll() {
  if (pid_ <= 0 || status_) return status_;
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) == pid_) status_ = status;
  return status_;
}

void SupervisedProcess::signal(int sig) const {
  if (running()) ::kill(pid_, sig);
}

std::string describe_status(int s) {
  if (WIFEXITED(s)) return "exited with status " + std::to_string(WEXITSTATUS(s));
  if (WIFSIGNALED(s))
    return "killed by signal " + std::to_string(WTERMSIG(s)) + " (" + strsignal(WTERMSIG(s)) + ")";
  return "ended (wait status " + std::to_string(s) + ")";
}

}  // namespace ilm::launch
