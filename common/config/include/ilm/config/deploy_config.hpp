#pragma once
// A deployment (config/deploy/<name>.yaml): which processes ilm-launch starts, with which
// arguments, and what their ending means; the same file gives the systemd units of a machine
// (systemd_units.hpp) and the integration tests' process lists. Every key is documented in
// config/deploy/*.yaml.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ilm/config/config_error.hpp"

namespace ilm {

enum class RestartPolicy { Never, OnFailure };

/// How a process runs as a systemd unit (`ilm-launch --emit-systemd`).
struct SystemdProcessSpec {
  bool unit = true;               ///< false: no unit (e.g. ilm-sim, which stands in for the robot)
  std::vector<std::string> args;  ///< appended to the unit's command line only (e.g. --no-live)
  std::string out_dir;            ///< with pass_out_dir: the unit's --out (default /var/lib/ilm/<name>)
};

struct ProcessSpec {
  std::string name;               ///< output prefix, log file name; unique in the deployment
  std::string command;            ///< a service or tool of this build (e.g. "ilm-solver") or a path
  std::vector<std::string> args;  ///< relative paths in args are relative to the repository root
  bool dds = true;                ///< gets `--domain N` (a DDS process of the service set)
  bool pass_out_dir = false;      ///< gets `--out <run dir>` (for example the monitor)
  bool may_exit = false;          ///< ending by itself with status 0 is expected (a replay that ends)
  /// When ilm-launch runs on a terminal: its output goes to a pseudo-terminal of its own, so that it
  /// can redraw a status in place (the monitor's live view), kept at the bottom of the launcher's
  /// screen. At most one process of a deployment.
  bool terminal = false;
  RestartPolicy restart = RestartPolicy::Never;
  int max_restarts = 3;      ///< with restart: on-failure
  double start_delay = 0.0;  ///< [s] after the launcher starts
  std::string member;        ///< DDS-Security identity (default: the deployment's security.member)
  /// Niceness (-20 highest priority .. 19 lowest) of the process and all its threads; unset: the
  /// launcher's own. Negative values need root or CAP_SYS_NICE.
  std::optional<int> nice;
  /// False: ilm-launch (and the tests) do not start it; it is there for its systemd unit, which
  /// the machine's administrator enables by hand (an optional extra such as a second backup).
  bool launch = true;
  std::string description;  ///< one line: what it is and where it runs (the unit's Description)
  SystemdProcessSpec systemd;
  /// Its name as a component of ilm-node (perception, solver, amcl, fusion, gamecontroller);
  /// with the deployment's `compose: true` it runs in the one ilm-node process (compose_components()).
  std::string component;
};

/// DDS-Security for every dds process of a deployment (docs/team-and-security.md), one switch: `enabled`.
struct SecuritySpec {
  bool enabled = false;
  std::string dir;             ///< deploy/security/make-certs.sh's output for the team
  std::string scope = "team";  ///< team (team/* topics protected) or all (every topic)
  std::string team;            ///< the team (partition team_<team>)
  std::string member;          ///< the identity of processes that name none
};

/// The systemd target that starts or stops a machine's units at once.
struct SystemdTargetSpec {
  std::string target;       ///< e.g. ilm-robot.target (default ilm-<deployment name>.target)
  std::string description;  ///< e.g. "ILM localization on the robot"
};

struct DeployConfig {
  std::string name;
  int domain = 0;
  double duration = 0.0;  ///< [s] stop everything after this; 0 = until Ctrl-C
  /// Fast DDS participant file for every dds process (`--dds-profiles`); empty: the processes'
  /// default (config/dds/loopback.xml, or ILM_DDS_PROFILES).
  std::string dds_profiles;
  SecuritySpec security;
  SystemdTargetSpec systemd;
  /// The `compose` key: the processes with a `component` (and launch: true) run as one ilm-node
  /// process, in `processes` already (compose_components()); false: each runs its own executable.
  bool compose = false;
  std::vector<ProcessSpec> processes;  ///< in start order; also those with launch: false
};

/// With `compose: true`, the processes are composed already (compose_components()).
DeployConfig load_deploy_config(const std::string& path);

/// The name of the one process that runs a composed deployment's components.
inline constexpr const char* kComposedProcessName = "ilm-node";

/// Replaces the launched processes that name a `component` by one ilm-node process at the place of
/// the first: its args are each component's name followed by the component's own args, in their
/// order; it restarts on failure when any of them does (up to the most restarts any allows),
/// starts at the first one's delay, and has their security member and niceness, which must agree.
/// A component cannot have pass_out_dir, terminal, may_exit or unit-only args (they belong to a
/// whole process). Fails (ConfigError naming `path` and the key) when they do not fit together.
void compose_components(DeployConfig& deployment, const std::string& path);

/// The processes ilm-launch starts (launch: true), in start order.
std::vector<ProcessSpec> launched_processes(const DeployConfig& deployment);

/// The arguments ilm-launch gives a process after its executable: `--domain N` and the
/// deployment's `--dds-profiles` (dds processes), `--out DIR` (pass_out_dir), then its own args.
std::vector<std::string> launch_arguments(const DeployConfig& deployment, const ProcessSpec& process,
                                          int domain, const std::string& out_dir);

/// The DDS-Security identity a dds process gets, as "NAME=value" environment entries
/// (ILM_DDS_SECURITY_DIR, _MEMBER, _SCOPE, ILM_TEAM); a relative security.dir is taken relative
/// to `root` (the repository root). Empty when security is off or the process is not a dds one.
std::vector<std::string> security_environment(const DeployConfig& deployment, const ProcessSpec& process,
                                              const std::filesystem::path& root);

}  // namespace ilm
