// ilm-launch as a real process: it runs a deployment for its duration, prefixes and keeps each
// process's output, forwards Ctrl-C, restarts per policy, and fails when a process dies that the
// deployment did not expect to die.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "child_process.hpp"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;
using ::testing::Not;

/// Runs ilm-launch on `deployment` (YAML text) with extra arguments; its output goes to a file, or
/// to `terminal` (a pseudo-terminal's slave device) when given.
class LaunchRun {
 public:
  LaunchRun(const std::string& deployment, const std::string& extra_args, const std::string& terminal = "")
      : deploy_(dir_.write("deploy.yaml", deployment)),
        out_dir_(dir_.path("run")),
        output_(dir_.path("output.txt")),
        launcher_({"/bin/sh", "-c",
                   "exec " + test::tool_binary("ilm-launch") + " " + deploy_ + " --out " + out_dir_ + " " +
                       extra_args + " > " + (terminal.empty() ? output_ : terminal) + " 2>&1"}) {}

  std::optional<int> wait(std::chrono::milliseconds timeout) { return launcher_.wait_for_exit(timeout); }
  test::ChildProcess& launcher() { return launcher_; }
  std::string output() const { return read_file(output_); }
  std::string log_of(const std::string& name) const { return read_file(out_dir_ + "/" + name + ".log"); }

 private:
  TempDir dir_;
  std::string deploy_, out_dir_, output_;
  test::ChildProcess launcher_;
};

int exit_code(const std::optional<int>& status) {
  return status && WIFEXITED(*status) ? WEXITSTATUS(*status) : -1;
}

TEST(Launcher, RunsForItsDurationAndKeepsEveryProcessOutput) {
  LaunchRun run(
      "name: duration_test\nprocesses:\n"
      "  - command: ilm-solver\n"
      "  - name: sleeper\n    command: sleep\n    args: ['30']\n    dds: false\n",
      "--duration 2 --domain " + std::to_string(test::domain(0)));
  const auto status = run.wait(15s);
  ASSERT_TRUE(status.has_value()) << "ilm-launch did not stop after its 2 s duration";
  EXPECT_EQ(exit_code(status), 0) << run.output();
  EXPECT_THAT(run.output(), HasSubstr("[ilm-solver] "));
  EXPECT_THAT(run.output(), HasSubstr("duration reached"));
  EXPECT_THAT(run.log_of("ilm-solver"), HasSubstr("solving landmarks"));
  EXPECT_THAT(run.log_of("ilm-solver"), HasSubstr("stopping"));  // it got SIGTERM and stopped cleanly
}

TEST(Launcher, FailsWhenAProcessDiesUnexpectedly) {
  LaunchRun run(
      "processes:\n"
      "  - name: sleeper\n    command: sleep\n    args: ['30']\n    dds: false\n"
      "  - name: crasher\n    command: sh\n    args: ['-c', 'sleep 0.5; exit 3']\n    dds: false\n",
      "");
  const auto status = run.wait(15s);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(exit_code(status), 1);
  EXPECT_THAT(run.output(), HasSubstr("FAILED: crasher exited with status 3"));
}

TEST(Launcher, RestartsOnFailureUpToItsLimit) {
  LaunchRun run(
      "processes:\n"
      "  - name: flaky\n    command: sh\n    args: ['-c', 'echo started; exit 1']\n    dds: false\n"
      "    restart: on-failure\n    max_restarts: 2\n",
      "");
  const auto status = run.wait(15s);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(exit_code(status), 1);
  const std::string log = run.log_of("flaky");
  std::size_t starts = 0;
  for (std::size_t at = log.find("started"); at != std::string::npos; at = log.find("started", at + 1))
    ++starts;
  EXPECT_EQ(starts, 3u) << "one start and two restarts";
}

TEST(Launcher, AnExpectedEndIsNotAFailure) {
  LaunchRun run(
      "processes:\n"
      "  - name: replay\n    command: sh\n    args: ['-c', 'echo replayed']\n    dds: false\n    may_exit: "
      "true\n",
      "");
  const auto status = run.wait(15s);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(exit_code(status), 0) << run.output();
  EXPECT_THAT(run.output(), HasSubstr("[replay] replayed"));
}

TEST(Launcher, ForwardsCtrlCAndStopsEverything) {
  LaunchRun run("processes:\n  - command: ilm-solver\n", "--domain " + std::to_string(test::domain(1)));
  ASSERT_TRUE(
      test::wait_until([&] { return run.log_of("ilm-solver").find("solving") != std::string::npos; }, 10s));
  run.launcher().signal(SIGINT);
  const auto status = run.wait(8s);
  ASSERT_TRUE(status.has_value()) << "ilm-launch did not stop after SIGINT";
  EXPECT_EQ(exit_code(status), 0) << run.output();
  EXPECT_THAT(run.output(), HasSubstr("interrupted"));
  EXPECT_THAT(run.log_of("ilm-solver"), HasSubstr("stopping"));
}

/// Niceness of every thread of the processes whose command line contains `needle`: field 19 of
/// each task's /proc stat, counted after the ")" that ends the command name.
std::vector<int> thread_niceness_of(const std::string& needle) {
  std::vector<int> niceness;
  std::error_code error;
  for (const auto& process : std::filesystem::directory_iterator("/proc", error)) {
    std::string cmdline = read_file(process.path() / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find(needle) == std::string::npos || cmdline.find("ilm-launch") != std::string::npos)
      continue;
    for (const auto& task : std::filesystem::directory_iterator(process.path() / "task", error)) {
      const std::string stat = read_file(task.path() / "stat");
      const std::size_t name_end = stat.rfind(')');
      if (name_end == std::string::npos) continue;  // the thread ended meanwhile
      std::istringstream fields(stat.substr(name_end + 1));
      std::vector<std::string> field(18);  // fields 3..20
      for (std::string& f : field) fields >> f;
      niceness.push_back(std::stoi(field[19 - 3]));
    }
  }
  return niceness;
}

TEST(Launcher, NiceSetsTheNicenessOfEveryThreadOfTheProcess) {
  LaunchRun run(
      "processes:\n"
      "  - command: ilm-solver\n    nice: 7\n"
      "  - name: shell\n    command: sh\n    args: ['-c', 'nice; exec sleep 30']\n    dds: false\n    nice: "
      "5\n",
      "--domain " + std::to_string(test::domain(2)));
  ASSERT_TRUE(
      test::wait_until([&] { return run.log_of("ilm-solver").find("solving") != std::string::npos; }, 10s));
  const std::vector<int> solver_threads = thread_niceness_of("--domain " + std::to_string(test::domain(2)));
  run.launcher().signal(SIGINT);
  ASSERT_TRUE(run.wait(8s).has_value());
  EXPECT_THAT(run.log_of("shell"), ::testing::StartsWith("5\n"));  // nice(1) without arguments prints it
  ASSERT_GT(solver_threads.size(), 3u) << "the solver and its Fast DDS threads";
  for (int n : solver_threads) EXPECT_EQ(n, 7);
}

/// A pseudo-terminal as a person's: the launcher writes to its slave, a thread reads everything
/// that arrives at its master.
class PseudoTerminal {
 public:
  PseudoTerminal() {
    master_ = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) throw std::runtime_error("no pty");
    char name[64];
    if (ptsname_r(master_, name, sizeof name) != 0) throw std::runtime_error("no pty name");
    slave_path_ = name;
    // Held open until close(): the master reads EIO, its end, only once no slave is open.
    slave_ = open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
    winsize size{};
    size.ws_row = 40;
    size.ws_col = 200;
    ioctl(master_, TIOCSWINSZ, &size);
    reader_ = std::thread([this] {
      char buffer[4096];
      for (ssize_t n; (n = read(master_, buffer, sizeof buffer)) > 0;) {
        std::lock_guard<std::mutex> lock(mutex_);
        text_.append(buffer, static_cast<std::size_t>(n));
      }
    });
  }
  ~PseudoTerminal() {
    close_slave();
    if (reader_.joinable()) reader_.join();
    ::close(master_);
  }
  const std::string& slave_path() const { return slave_path_; }
  /// Once the launcher ended: the rest of its output arrives, then the reader ends.
  void close_slave() {
    if (slave_ >= 0) ::close(slave_);
    slave_ = -1;
  }
  std::string text() {
    std::lock_guard<std::mutex> lock(mutex_);
    return text_;
  }
  std::string all_text() {
    close_slave();
    if (reader_.joinable()) reader_.join();
    return text_;
  }

 private:
  int master_ = -1, slave_ = -1;
  std::string slave_path_;
  std::mutex mutex_;
  std::string text_;
  std::thread reader_;
};

// A monitor with the terminal and a process that prints lines beside it.
const char* const kMonitorDeployment =
    "processes:\n"
    "  - command: ilm-monitor\n    pass_out_dir: true\n    terminal: true\n    args: [--no-mcap]\n"
    "  - name: ticker\n    command: sh\n    args: ['-c', 'while true; do echo tick; sleep 0.3; done']\n"
    "    dds: false\n";

TEST(Launcher, OnATerminalTheMonitorsViewRefreshesInPlaceBelowTheOtherLines) {
  PseudoTerminal terminal;
  LaunchRun run(kMonitorDeployment, "--domain " + std::to_string(test::domain(3)), terminal.slave_path());
  // Two frames drawn and a line of the ticker between or after them: the view was erased and drawn
  // again in place.
  const auto redrawn = [&] {
    const std::string t = terminal.text();
    const std::size_t first = t.find("robot1: no fused_state yet");
    return first != std::string::npos &&
           t.find("robot1: no fused_state yet", first + 1) != std::string::npos &&
           t.find("A\033[J", first) != std::string::npos;
  };
  ASSERT_TRUE(test::wait_until(redrawn, 30s)) << terminal.text();
  run.launcher().signal(SIGINT);
  const auto status = run.wait(15s);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(exit_code(status), 0);
  const std::string screen = terminal.all_text();
  // The view is drawn as a screen (a header line, the robot's line first), not as prefixed lines.
  EXPECT_THAT(screen, HasSubstr("ilm-monitor "));
  EXPECT_THAT(screen, HasSubstr("\nrobot1: no fused_state yet"));
  EXPECT_THAT(screen, Not(HasSubstr("ilm-monitor status:")));
  EXPECT_THAT(screen,
              Not(HasSubstr("\033[?2026h")));  // the monitor's frame brackets are the launcher's to read
  // The other process's lines go on, prefixed, as without a terminal; the summary after the stop.
  EXPECT_THAT(screen, HasSubstr("[ticker] tick"));
  EXPECT_THAT(screen, HasSubstr("[ilm-monitor] ilm-monitor: "));
  // The monitor's log keeps the view as plain lines.
  const std::string log = run.log_of("ilm-monitor");
  EXPECT_THAT(log, HasSubstr("robot1: no fused_state yet"));
  EXPECT_EQ(log.find('\033'), std::string::npos) << log;
}

TEST(Launcher, WithoutATerminalTheMonitorsViewIsPlainPrefixedLines) {
  LaunchRun run(kMonitorDeployment, "--domain " + std::to_string(test::domain(4)));
  const auto printed = [&] {
    const std::string out = run.output();
    return out.find("[ilm-monitor] ilm-monitor status:") != std::string::npos &&
           out.find("[ilm-monitor]   robot1: no fused_state yet") != std::string::npos;
  };
  ASSERT_TRUE(test::wait_until(printed, 30s)) << run.output();
  run.launcher().signal(SIGINT);
  ASSERT_TRUE(run.wait(15s).has_value());
  EXPECT_EQ(run.output().find('\033'), std::string::npos) << run.output();
  EXPECT_THAT(run.output(), HasSubstr("[ticker] tick"));
}

/// ilm-launch refuses `deployment` with status 2 and a message that contains each of `mentions`.
void expect_refused(const std::string& deployment, const std::vector<std::string>& mentions) {
  LaunchRun run(deployment, "");
  const auto status = run.wait(10s);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(exit_code(status), 2);
  for (const std::string& mention : mentions) EXPECT_THAT(run.output(), HasSubstr(mention));
}

TEST(Launcher, BadNiceNamesTheKeyAndTheRange) {
  expect_refused("processes:\n  - command: ilm-solver\n    nice: -30\n", {"processes[0].nice", "[-20, 19]"});
}

TEST(Launcher, TwoProcessesCannotBothHaveTheTerminal) {
  expect_refused(
      "processes:\n  - command: ilm-monitor\n    terminal: true\n  - command: ilm-solver\n    terminal: "
      "true\n",
      {"processes[1].terminal", "'ilm-monitor' has it"});
}

TEST(Launcher, BadDeploymentNamesTheFileAndKey) {
  expect_refused("processes:\n  - command: ilm-solver\n    restrat: never\n",
                 {"deploy.yaml", "processes[0].restrat"});
}

}  // namespace
}  // namespace ilm
