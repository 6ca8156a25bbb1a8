#pragma once
// A deployment (config/deploy/<name>.yaml) as systemd units: one service per process that has a
// unit, and one target that starts or stops the machine's set at once. What `ilm-launch
// --emit-systemd DIR` writes, and what deploy/systemd/ holds (deploy/systemd/generate.sh; a test
// fails when the two differ).
//
// Under systemd the machine's own settings come from /etc/ilm/ilm.env (DDS domain, participant
// file, addresses, robot id: the services read them from the environment), so a unit carries no
// --domain and no --dds-profiles; every unit restarts on failure (a service set started at boot
// has no run to end, which is what the launcher's restart: never means).

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "ilm/config/deploy_config.hpp"

namespace ilm {

struct SystemdUnitOptions {
  std::filesystem::path checkout = "/opt/ilm";  ///< where the repository lives on the machine
  std::string env_file = "/etc/ilm/ilm.env";    ///< the machine's settings
  /// The deployment file as the units' header names it (e.g. config/deploy/robot.yaml).
  std::string source;
  /// The executable of a command, relative to the checkout (build/release/services/ilm-fusion/
  /// ilm-fusion); throws when there is none. A command with a '/' is taken as a path instead.
  std::function<std::filesystem::path(const std::string& command)> executable;
};

struct UnitFile {
  std::string name;  ///< e.g. ilm-fusion.service
  std::string text;
};

/// The target first, then one service per process with a unit, in the deployment's order.
std::vector<UnitFile> systemd_units(const DeployConfig& deployment, const SystemdUnitOptions& options);

/// One word of an ExecStart= line: quoted when it has blanks or quotes, with systemd's
/// specifier (%) and variable ($) characters doubled.
std::string systemd_quote(const std::string& word);

}  // namespace ilm
