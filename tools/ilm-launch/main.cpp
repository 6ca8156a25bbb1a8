// ilm-launch: starts the processes of a deployment (config/deploy/<name>.yaml), prefixes their
// output with their names, forwards Ctrl-C, stops them all after --duration, keeps each one's log
// in the run folder, and exits non-zero when a process ended that the deployment did not expect.
// Before and after the run it removes the shared-memory files of killed Fast DDS processes.
// With --emit-systemd it starts nothing and writes the deployment's systemd units instead
// (deploy/systemd/generate.sh, docs/deployments.md).
//
//   ilm-launch config/deploy/<name>.yaml [--duration S] [--out DIR] [--domain N]
//   ilm-launch config/deploy/<name>.yaml --emit-systemd DIR [--checkout /opt/ilm]
#include <CLI/CLI.hpp>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "ilm/config/deploy_config.hpp"
#include "ilm/config/systemd_units.hpp"
#include "ilm/dds/shm_segments.hpp"
#include "launcher.hpp"

namespace {

namespace fs = std::filesystem;

/// Writes the deployment's units into `dir` (created if need be) and names each on stdout.
void emit_systemd_units(const ilm::DeployConfig& deployment, const std::string& deploy_path,
                        const fs::path& dir, const fs::path& checkout, const fs::path& build_dir) {
  if (!checkout.is_absolute()) throw std::runtime_error("--checkout must be an absolute path");
  ilm::SystemdUnitOptions options;
  options.checkout = checkout;
  const fs::path source = fs::weakly_canonical(deploy_path);
  const fs::path relative = source.lexically_relative(fs::path(ILM_SOURCE_DIR));
  options.source = relative.empty() || *relative.begin() == ".." ? source.string() : relative.string();
  // The units run the release build deploy/build.sh makes in the checkout; whether a command is
  // a service or a tool is what this build says.
  options.executable = [&build_dir](const std::string& command) {
    const auto in_build = ilm::launch::executable_in_build(build_dir, command);
    if (!in_build)
      throw std::runtime_error("process command '" + command + "' is neither a service nor a tool of " +
                               build_dir.string() + " (build first: deploy/build.sh)");
    return fs::path("build/release") / *in_build;
  };
  fs::create_directories(dir);
  for (const ilm::UnitFile& unit : ilm::systemd_units(deployment, options)) {
    std::ofstream out(dir / unit.name);
    out << unit.text;
    if (!out) throw std::runtime_error("cannot write " + (dir / unit.name).string());
    std::cout << (dir / unit.name).string() << '\n';
  }
}

}  // namespace

int main(int argc, char** argv) {
  ilm::dds::ShutdownSignal shutdown;  // before any thread: the output readers inherit the mask
  CLI::App cli{"Starts and supervises the processes of a deployment."};
  std::string deploy_path, out_dir, dds_profiles, systemd_dir, checkout = "/opt/ilm";
  double duration = -1.0;
  int domain = -1;
  cli.add_option("deployment", deploy_path, "deployment YAML (config/deploy/)")->required();
  cli.add_option("--duration", duration,
                 "stop everything after S seconds (default: the file's, else until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--out", out_dir,
                 "run folder for logs, report and figures (default: a new folder under runs/)");
  cli.add_option("--domain", domain, "DDS domain for every process (default: the file's)")
      ->check(CLI::Range(0, 232))
      ->envname("ILM_DDS_DOMAIN");
  cli.add_option("--dds-profiles", dds_profiles,
                 "participant file for every DDS process (default: the file's dds_profiles); e.g. "
                 "config/dds/two_host_discovery.xml for a robot.yaml on a team network");
  cli.add_option("--emit-systemd", systemd_dir,
                 "start nothing: write the deployment's systemd units (a target and a service per "
                 "process) into DIR");
  cli.add_option("--checkout", checkout, "with --emit-systemd: where the repository lives on the machine")
      ->capture_default_str();
  CLI11_PARSE(cli, argc, argv);
  try {
    ilm::DeployConfig deployment = ilm::load_deploy_config(deploy_path);
    // This binary is <build>/tools/ilm-launch: the services are beside it.
    const fs::path build_dir = fs::read_symlink("/proc/self/exe").parent_path().parent_path();
    if (!systemd_dir.empty()) {
      emit_systemd_units(deployment, deploy_path, fs::absolute(systemd_dir), checkout, build_dir);
      return 0;
    }
    if (!dds_profiles.empty()) deployment.dds_profiles = fs::absolute(dds_profiles).string();
    ilm::launch::LaunchOptions options;
    options.domain = domain >= 0 ? domain : deployment.domain;
    options.duration = duration >= 0.0 ? duration : deployment.duration;
    if (out_dir.empty()) {
      char stamp[32];
      const std::time_t now = std::time(nullptr);
      std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
      out_dir = (fs::path(ILM_SOURCE_DIR) / "runs" / (deployment.name + "-" + stamp)).string();
    }
    options.out_dir = fs::absolute(out_dir);
    options.build_dir = build_dir;
    // Relative paths in deployments (config/...) are relative to the repository root.
    fs::current_path(ILM_SOURCE_DIR);
    // A process killed with SIGKILL (here or in an earlier run) leaves its Fast DDS shared-memory
    // files behind; nobody else ever removes them (shm_segments.hpp).
    const auto clean_shared_memory = [](const char* when) {
      if (const std::size_t removed = ilm::dds::remove_orphaned_shm_segments())
        std::cerr << "ilm-launch: removed " << removed << " orphaned Fast DDS shared-memory segment(s) "
                  << when << '\n';
    };
    clean_shared_memory("left by an earlier run");
    ilm::launch::Launcher launcher(deployment, options);
    const int status = launcher.run(shutdown);
    clean_shared_memory("left by a killed process");
    return status;
  } catch (const std::exception& e) {
    std::cerr << "ilm-launch: " << e.what() << '\n';
    return 2;
  }
}
