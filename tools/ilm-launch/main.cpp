// ilm-launch: starts the processes of a deployment (config/deploy/<name>.yaml), prefixes their
// output with their names, forwards Ctrl-C, stops them all after --duration, keeps each one's log
// in the run folder, and exits non-zero when a process ended that the deployment did not expect.
// Before and after the run it removes the shared-memory files of killed Fast DDS processes.
//
//   ilm-launch config/deploy/<name>.yaml [--duration S] [--out DIR] [--domain N]
#include <CLI/CLI.hpp>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "ilm/config/deploy_config.hpp"
#include "ilm/dds/shm_segments.hpp"
#include "launcher.hpp"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  ilm::dds::ShutdownSignal shutdown;  // before any thread: the output readers inherit the mask
  CLI::App cli{"Starts and supervises the processes of a deployment."};
  std::string deploy_path, out_dir, dds_profiles;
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
  CLI11_PARSE(cli, argc, argv);
  try {
    ilm::DeployConfig deployment = ilm::load_deploy_config(deploy_path);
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
    // This binary is <build>/tools/ilm-launch: the services are beside it.
    options.build_dir = fs::read_symlink("/proc/self/exe").parent_path().parent_path();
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
