// A deployment as systemd units (ilm-launch --emit-systemd): which processes get a unit, what a
// unit runs (the deployment's arguments, the unit's own, the checkout's executable, no --domain),
// the target every unit is part of, the DDS-Security identity, and ExecStart quoting. Also the
// deployment keys the units read (launch, description, systemd) and the launcher's arguments.
// That deploy/systemd/ holds exactly what the shipped deployments give is checked by
// deploy/systemd/generate.sh --check (tools.ilm_launch.systemd_units_match_deployments).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ilm/config/systemd_units.hpp"
#include "temp_dir.hpp"

namespace ilm {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;

SystemdUnitOptions options_for_test() {
  SystemdUnitOptions options;
  options.checkout = "/srv/ilm";
  options.source = "config/deploy/test.yaml";
  options.executable = [](const std::string& command) {
    return std::filesystem::path("build/release/services") / command / command;
  };
  return options;
}

std::vector<std::string> names_of(const std::vector<UnitFile>& units) {
  std::vector<std::string> names;
  for (const UnitFile& u : units) names.push_back(u.name);
  return names;
}

const UnitFile& unit_named(const std::vector<UnitFile>& units, const std::string& name) {
  for (const UnitFile& u : units)
    if (u.name == name) return u;
  throw std::runtime_error("no unit " + name);
}

TEST(SystemdUnits, TheRobotsUnitsAreItsServicesWithoutTheSimulatorAndTheBenchRecorder) {
  const DeployConfig robot = load_deploy_config(std::string(ILM_SOURCE_DIR) + "/config/deploy/robot.yaml");
  ASSERT_TRUE(robot.compose) << "the robot runs its components in one process";
  const auto units = systemd_units(robot, options_for_test());
  EXPECT_THAT(names_of(units), ElementsAre("ilm-robot.target", "ilm-node.service", "ilm-amcl.service"));
  EXPECT_THAT(unit_named(units, "ilm-node.service").text,
              HasSubstr("ExecStart=/srv/ilm/build/release/services/ilm-node/ilm-node fusion --config "
                        "config/localizer/ilm.yaml solver --config"));
  // ilm-amcl has a unit but ilm-launch does not start it.
  std::vector<std::string> launched;
  for (const ProcessSpec& p : launched_processes(robot)) launched.push_back(p.name);
  EXPECT_THAT(launched, ElementsAre("ilm-monitor-onboard", "ilm-node", "ilm-sim"));
}

TEST(SystemdUnits, AServiceRunsTheDeploymentsArgumentsFromTheCheckoutWithTheMachinesSettings) {
  TempDir dir;
  const DeployConfig d = load_deploy_config(dir.write("test.yaml", R"(
name: bench
dds_profiles: config/dds/two_host.xml
systemd: {target: ilm-bench.target, description: ILM localization on the bench}
processes:
  - command: ilm-solver
    name: ilm-solver-a
    description: solver A, on the bench
    args: [--config, config/localizer/ilm.yaml, --strength, "20"]
    restart: on-failure
    nice: -5
  - command: ilm-monitor
    pass_out_dir: true
    systemd: {args: [--no-live]}
)"));
  const auto units = systemd_units(d, options_for_test());
  ASSERT_THAT(names_of(units),
              ElementsAre("ilm-bench.target", "ilm-solver-a.service", "ilm-monitor.service"));
  const std::string& solver = units[1].text;
  EXPECT_THAT(solver, HasSubstr("\nDescription=ILM localization: solver A, on the bench\n"));
  EXPECT_THAT(solver, HasSubstr("\nExecStart=/srv/ilm/build/release/services/ilm-solver/ilm-solver --config "
                                "config/localizer/ilm.yaml --strength 20\n"));
  EXPECT_THAT(solver, HasSubstr("\nWorkingDirectory=/srv/ilm\n"));
  EXPECT_THAT(solver, HasSubstr("\nEnvironmentFile=/etc/ilm/ilm.env\n"));
  EXPECT_THAT(solver, HasSubstr("\nPartOf=ilm-bench.target\n"));
  EXPECT_THAT(solver, HasSubstr("\nWantedBy=ilm-bench.target\n"));
  EXPECT_THAT(solver, HasSubstr("\nRestart=on-failure\n"));
  EXPECT_THAT(solver, HasSubstr("\nNice=-5\n"));
  EXPECT_THAT(solver, HasSubstr("# Generated from config/deploy/test.yaml by ilm-launch --emit-systemd"));
  // Domain and participant file come from the environment file, not the deployment.
  EXPECT_THAT(solver, Not(HasSubstr("--domain")));
  EXPECT_THAT(solver, Not(HasSubstr("--dds-profiles")));
  EXPECT_THAT(solver, Not(HasSubstr("StateDirectory")));
  EXPECT_THAT(units[2].text, Not(HasSubstr("Nice=")));
  // A process without a description is described by its name; its run folder is its state directory.
  const std::string& monitor = units[2].text;
  EXPECT_THAT(monitor, HasSubstr("\nDescription=ILM localization: ilm-monitor\n"));
  EXPECT_THAT(monitor, HasSubstr("\nStateDirectory=ilm\n"));
  EXPECT_THAT(monitor, HasSubstr(" --no-live --out /var/lib/ilm/ilm-monitor\n"));
  // Even a process the launcher never restarts: under systemd there is no run to end.
  EXPECT_THAT(monitor, HasSubstr("\nRestart=on-failure\n"));
  const std::string& target = units[0].text;
  EXPECT_THAT(target, HasSubstr("\nDescription=ILM localization on the bench\n"));
  EXPECT_THAT(target, HasSubstr("\nWantedBy=multi-user.target\n"));
}

TEST(SystemdUnits, ASecuredProcessGetsItsMembersIdentityAndUnitFalseGivesNoUnit) {
  TempDir dir;
  const DeployConfig d = load_deploy_config(dir.write("secure.yaml", R"(
security: {enabled: true, dir: deploy/security/generated/bitbots, team: bitbots}
processes:
  - command: ilm-fusion
    member: robot2
  - command: ilm-sim
    member: robot2
    systemd: {unit: false}
)"));
  const auto units = systemd_units(d, options_for_test());
  ASSERT_THAT(names_of(units), ElementsAre("ilm-secure.target", "ilm-fusion.service"));
  const std::string& fusion = unit_named(units, "ilm-fusion.service").text;
  EXPECT_THAT(fusion,
              HasSubstr("\nEnvironment=ILM_DDS_SECURITY_DIR=/srv/ilm/deploy/security/generated/bitbots\n"));
  EXPECT_THAT(fusion, HasSubstr("\nEnvironment=ILM_DDS_SECURITY_MEMBER=robot2\n"));
  EXPECT_THAT(fusion, HasSubstr("\nEnvironment=ILM_DDS_SECURITY_SCOPE=team\n"));
  EXPECT_THAT(fusion, HasSubstr("\nEnvironment=ILM_TEAM=bitbots\n"));
}

TEST(SystemdUnits, ExecStartWordsAreQuotedWhereSystemdWouldSplitOrExpandThem) {
  EXPECT_EQ(systemd_quote("config/localizer/ilm.yaml"), "config/localizer/ilm.yaml");
  EXPECT_EQ(systemd_quote("two words"), "\"two words\"");
  EXPECT_EQ(systemd_quote(""), "\"\"");
  EXPECT_EQ(systemd_quote("say \"hi\""), "\"say \\\"hi\\\"\"");
  EXPECT_EQ(systemd_quote("100%"), "100%%");
  EXPECT_EQ(systemd_quote("$HOME"), "$$HOME");
}

TEST(DeployConfigKeys, LaunchFalseIsNotStartedAndTheLauncherArgumentsComeInItsOrder) {
  TempDir dir;
  const DeployConfig d = load_deploy_config(dir.write("d.yaml", R"(
dds_profiles: config/dds/two_host.xml
processes:
  - command: ilm-monitor
    pass_out_dir: true
    args: [--robot-id, robot1]
  - command: ilm-discovery-server
    launch: false
)"));
  ASSERT_EQ(launched_processes(d).size(), 1u);
  EXPECT_THAT(launch_arguments(d, d.processes[0], 7, "/tmp/run"),
              ElementsAre("--domain", "7", "--dds-profiles", "config/dds/two_host.xml", "--out", "/tmp/run",
                          "--robot-id", "robot1"));
  EXPECT_EQ(d.systemd.target, "ilm-d.target");
}

TEST(DeployConfigKeys, TheMonitorHasTheTerminalWhereAPersonWatchesTheRun) {
  const auto terminal_of = [](const std::string& name) {
    std::vector<std::string> with;
    for (const ProcessSpec& p :
         load_deploy_config(std::string(ILM_SOURCE_DIR) + "/config/deploy/" + name).processes)
      if (p.terminal) with.push_back(p.name);
    return with;
  };
  for (const char* name : {"sim.yaml", "sim_camera.yaml", "sim_failover.yaml", "sim_game.yaml",
                           "sim_ros.yaml", "sim_team.yaml", "sim_team_secure.yaml", "laptop.yaml"})
    EXPECT_THAT(terminal_of(name), ElementsAre("ilm-monitor")) << name;
  EXPECT_THAT(terminal_of("robot.yaml"), ::testing::IsEmpty()) << "the onboard recorder shows no view";
}

TEST(DeployConfigKeys, BadSystemdOrTerminalKeysAreRefusedNamingTheKey) {
  TempDir dir;
  const auto error_of = [&](const std::string& text) -> std::string {
    try {
      load_deploy_config(dir.write("bad.yaml", text));
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_THAT(error_of("processes:\n  - command: ilm-fusion\n    systemd: {restart: always}\n"),
              HasSubstr("restart"));
  EXPECT_THAT(error_of("processes:\n  - command: ilm-fusion\n    systemd: {out_dir: /var/lib/x}\n"),
              HasSubstr("pass_out_dir"));
  EXPECT_THAT(error_of("systemd: {target: ilm-robot}\nprocesses:\n  - command: ilm-fusion\n"),
              HasSubstr("NAME.target"));
  EXPECT_THAT(error_of("processes:\n  - command: ilm-fusion\n    launch: false\n"),
              HasSubstr("launch: true"));
  EXPECT_THAT(
      error_of("processes:\n  - command: ilm-monitor\n    terminal: true\n  - command: ilm-sim\n"
               "    terminal: true\n"),
      HasSubstr("'processes[1].terminal': only one process can have the terminal, and 'ilm-monitor' has it"));
}

}  // namespace
}  // namespace ilm
