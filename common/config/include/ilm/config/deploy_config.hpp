#pragma once
// A deployment (config/deploy/<name>.yaml): which processes ilm-launch starts, with which
// arguments, and what their ending means. Every key is documented in config/deploy/*.yaml.

#include <optional>
#include <string>
#include <vector>

#include "ilm/config/config_error.hpp"

namespace ilm {

enum class RestartPolicy { Never, OnFailure };

struct ProcessSpec {
  std::string name;               ///< output prefix, log file name; unique in the deployment
  std::string command;            ///< a service or tool of this build (e.g. "ilm-solver") or a path
  std::vector<std::string> args;  ///< relative paths in args are relative to the repository root
  bool dds = true;                ///< gets `--domain N` (a DDS process of the service set)
  bool pass_out_dir = false;      ///< gets `--out <run dir>` (for example the monitor)
  bool may_exit = false;          ///< ending by itself with status 0 is expected (a replay that ends)
  RestartPolicy restart = RestartPolicy::Never;
  int max_restarts = 3;      ///< with restart: on-failure
  double start_delay = 0.0;  ///< [s] after the launcher starts
  std::string member;        ///< DDS-Security identity (default: the deployment's security.member)
  /// Niceness (-20 highest priority .. 19 lowest) of the process and all its threads; unset: the
  /// launcher's own. Negative values need root or CAP_SYS_NICE.
  std::optional<int> nice;
};

/// DDS-Security for every dds process of a deployment, one switch: `enabled` (docs/team-and-security.md).
struct SecuritySpec {
  bool enabled = false;
  std::string dir;             ///< deploy/security/make-certs.sh's output for the team
  std::string scope = "team";  ///< team (team/* topics protected) or all (every topic)
  std::string team;            ///< the team (partition team_<team>)
  std::string member;          ///< the identity of processes that name none
};

struct DeployConfig {
  std::string name;
  int domain = 0;
  double duration = 0.0;  ///< [s] stop everything after this; 0 = until Ctrl-C
  /// Fast DDS participant file for every dds process (`--dds-profiles`); empty: the processes'
  /// default (config/dds/loopback.xml, or ILM_DDS_PROFILES).
  std::string dds_profiles;
  SecuritySpec security;
  std::vector<ProcessSpec> processes;
};

DeployConfig load_deploy_config(const std::string& path);

}  // namespace ilm
