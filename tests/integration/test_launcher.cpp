// ilm-launch as a real process: it runs a deployment for its duration, prefixes and keeps each
// process's output, forwards Ctrl-C, restarts per policy, and fails when a process dies that the
// deployment did not expect to die.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "child_process.hpp"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

/// Runs ilm-launch on `deployment` (YAML text) with extra arguments; its output goes to a file.
class LaunchRun {
 public:
  LaunchRun(const std::string& deployment, const std::string& extra_args)
      : deploy_(dir_.write("deploy.yaml", deployment)),
        out_dir_(dir_.path("run")),
        output_(dir_.path("output.txt")),
        launcher_({"/bin/sh", "-c",
                   "exec " + test::tool_binary("ilm-launch") + " " + deploy_ + " --out " + out_dir_ + " " +
                       extra_args + " > " + output_ + " 2>&1"}) {}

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

TEST(Launcher, BadDeploymentNamesTheFileAndKey) {
  expect_refused("processes:\n  - command: ilm-solver\n    restrat: never\n",
                 {"deploy.yaml", "processes[0].restrat"});
}

}  // namespace
}  // namespace ilm
