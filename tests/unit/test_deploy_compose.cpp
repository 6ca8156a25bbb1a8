// A deployment's `compose` key (compose_components()): the processes that name a `component` run
// as one ilm-node process with each component's own args in their order, the rest as before; what
// does not fit into one process is refused with the file, the key and why. And the shipped
// deployments: sim_composed.yaml composes exactly what sim.yaml runs apart.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ilm/config/deploy_config.hpp"
#include "temp_dir.hpp"

namespace ilm {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const char* kSeparate = R"(
name: robot
processes:
  - command: ilm-monitor
    pass_out_dir: true
  - command: ilm-fusion
    component: fusion
    args: [--config, config/localizer/ilm.yaml]
    restart: on-failure
  - command: ilm-solver
    name: ilm-solver-onboard
    component: solver
    args: [--strength, "10", --process-name, ilm-solver-onboard]
    restart: on-failure
    max_restarts: 10
  - command: ilm-amcl
    component: amcl
    launch: false
  - command: ilm-perception
    component: perception
    start_delay: 0.5
  - command: ilm-sim
    start_delay: 1.0
)";

std::vector<std::string> names_of(const DeployConfig& d) {
  std::vector<std::string> names;
  for (const ProcessSpec& p : d.processes) names.push_back(p.name);
  return names;
}

TEST(DeployCompose, WithoutTheKeyEveryProcessRunsItsOwnExecutable) {
  TempDir dir;
  const DeployConfig d = load_deploy_config(dir.write("d.yaml", kSeparate));
  EXPECT_FALSE(d.compose);
  EXPECT_THAT(names_of(d), ElementsAre("ilm-monitor", "ilm-fusion", "ilm-solver-onboard", "ilm-amcl",
                                       "ilm-perception", "ilm-sim"));
  EXPECT_EQ(d.processes[1].component, "fusion");
}

TEST(DeployCompose, TheComponentsBecomeOneNodeWithTheirArgsInOrderWhereTheFirstWas) {
  TempDir dir;
  const DeployConfig d = load_deploy_config(dir.write("d.yaml", std::string("compose: true\n") + kSeparate));
  ASSERT_TRUE(d.compose);
  // aMCL is there for its unit only (launch: false): it stays a process of its own.
  EXPECT_THAT(names_of(d), ElementsAre("ilm-monitor", "ilm-node", "ilm-amcl", "ilm-sim"));
  const ProcessSpec& node = d.processes[1];
  EXPECT_EQ(node.command, "ilm-node");
  EXPECT_TRUE(node.dds);
  EXPECT_THAT(node.args,
              ElementsAre("fusion", "--config", "config/localizer/ilm.yaml", "solver", "--strength", "10",
                          "--process-name", "ilm-solver-onboard", "perception"));
  // One component that restarts on failure makes the node restart, as often as any allows.
  EXPECT_EQ(node.restart, RestartPolicy::OnFailure);
  EXPECT_EQ(node.max_restarts, 10);
  EXPECT_DOUBLE_EQ(node.start_delay, 0.0);  // the first component's
  EXPECT_THAT(node.description, HasSubstr("ilm-fusion, ilm-solver-onboard, ilm-perception"));
  EXPECT_THAT(launch_arguments(d, node, 7, "/tmp/run"),
              ElementsAre("--domain", "7", "fusion", "--config", "config/localizer/ilm.yaml", "solver",
                          "--strength", "10", "--process-name", "ilm-solver-onboard", "perception"));
}

void expect_refused(const std::string& yaml, const std::string& key, const std::string& reason) {
  TempDir dir;
  const std::string path = dir.write("bad.yaml", yaml);
  try {
    load_deploy_config(path);
    FAIL() << "accepted:\n" << yaml;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), key);
    EXPECT_THAT(e.reason(), HasSubstr(reason));
  }
}

TEST(DeployCompose, WhatCannotShareOneProcessIsRefusedWithTheKeyAndWhy) {
  expect_refused(R"(
compose: true
processes:
  - {command: ilm-fusion, component: fusion}
  - {command: ilm-monitor, component: monitor, pass_out_dir: true}
)",
                 "processes[1].pass_out_dir", "run folder");
  expect_refused(R"(
compose: true
processes:
  - {command: ilm-fusion, component: fusion}
  - {command: ilm-solver, component: solver, nice: 5}
)",
                 "processes[1].nice", "one niceness");
  expect_refused(R"(
compose: true
processes:
  - {command: ilm-solver, component: solver}
  - {command: ilm-solver, name: second, component: solver}
)",
                 "processes[1].component", "composed twice");
  expect_refused(R"(
compose: true
processes:
  - {command: ilm-sim}
)",
                 "compose", "no launched process names a component");
  expect_refused(R"(
processes:
  - {command: ilm-solver, component: --solver}
)",
                 "processes[0].component", "a component's name");
  expect_refused(R"(
compose: true
processes:
  - {command: ilm-fusion, component: fusion}
  - {command: ilm-sim, name: ilm-node}
)",
                 "processes[1].name", "composed process's name");
}

TEST(DeployCompose, SimComposedRunsWhatSimRunsApartWithTheSameArgs) {
  const DeployConfig apart = load_deploy_config(std::string(ILM_SOURCE_DIR) + "/config/deploy/sim.yaml");
  const DeployConfig composed =
      load_deploy_config(std::string(ILM_SOURCE_DIR) + "/config/deploy/sim_composed.yaml");
  std::vector<std::string> expected;
  std::vector<std::string> others_apart, others_composed;
  for (const ProcessSpec& p : launched_processes(apart)) {
    if (p.component.empty()) {
      others_apart.push_back(p.command);
      continue;
    }
    expected.push_back(p.component);
    expected.insert(expected.end(), p.args.begin(), p.args.end());
  }
  std::vector<std::string> node_args;
  for (const ProcessSpec& p : launched_processes(composed)) {
    if (p.command == kComposedProcessName)
      node_args = p.args;
    else
      others_composed.push_back(p.command);
  }
  EXPECT_EQ(node_args, expected);
  EXPECT_EQ(others_composed, others_apart);
}

}  // namespace
}  // namespace ilm
