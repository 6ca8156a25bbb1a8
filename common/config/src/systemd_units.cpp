#include "ilm/config/systemd_units.hpp"

#include <sstream>

namespace ilm {
namespace {

namespace fs = std::filesystem;

std::string header_lines(const std::string& first, const DeployConfig& deployment,
                         const SystemdUnitOptions& options) {
  std::ostringstream out;
  out << "# " << first << '\n';
  out << "# Part of " << deployment.systemd.target << " (deploy/systemd/README.md). The checkout lives in "
      << options.checkout.string() << " and is built with\n"
      << "# deploy/build.sh; addresses, domain and robot come from " << options.env_file << ".\n";
  return out.str();
}

std::string generated_line(const SystemdUnitOptions& options) {
  if (options.source.empty()) return "";
  return "# Generated from " + options.source +
         " by ilm-launch --emit-systemd (deploy/systemd/generate.sh):\n# edit that file, not this one.\n";
}

UnitFile target_unit(const DeployConfig& deployment, const SystemdUnitOptions& options) {
  const SystemdTargetSpec& target = deployment.systemd;
  std::ostringstream out;
  out << "# " << target.description << ": systemctl start " << target.target
      << " (deploy/systemd/README.md).\n"
      << generated_line(options) << "[Unit]\n"
      << "Description=" << target.description << '\n'
      << "Wants=network-online.target\n"
      << "After=network-online.target\n"
      << "\n"
      << "[Install]\n"
      << "WantedBy=multi-user.target\n";
  return {target.target, out.str()};
}

std::string exec_start(const ProcessSpec& process, const SystemdUnitOptions& options) {
  const fs::path executable = process.command.find('/') != std::string::npos
                                  ? fs::path(process.command)
                                  : options.executable(process.command);
  std::vector<std::string> words{
      (executable.is_absolute() ? executable : options.checkout / executable).string()};
  words.insert(words.end(), process.args.begin(), process.args.end());
  words.insert(words.end(), process.systemd.args.begin(), process.systemd.args.end());
  if (process.pass_out_dir)
    words.insert(words.end(), {"--out", process.systemd.out_dir.empty() ? "/var/lib/ilm/" + process.name
                                                                        : process.systemd.out_dir});
  std::string line;
  for (const std::string& word : words) line += (line.empty() ? "" : " ") + systemd_quote(word);
  return line;
}

UnitFile service_unit(const DeployConfig& deployment, const ProcessSpec& process,
                      const SystemdUnitOptions& options) {
  const std::string description = process.description.empty() ? process.name : process.description;
  std::ostringstream out;
  out << header_lines(description, deployment, options) << generated_line(options) << "[Unit]\n"
      << "Description=ILM localization: " << description << '\n'
      << "Wants=network-online.target\n"
      << "After=network-online.target\n"
      << "PartOf=" << deployment.systemd.target << '\n'
      << "\n"
      << "[Service]\n"
      << "Type=simple\n"
      << "EnvironmentFile=" << options.env_file << '\n'
      << "WorkingDirectory=" << options.checkout.string() << '\n';
  // A process that writes a run folder (the monitor) gets /var/lib/ilm, created by systemd.
  if (process.pass_out_dir) out << "StateDirectory=ilm\n";
  if (process.nice) out << "Nice=" << *process.nice << '\n';
  for (const std::string& entry : security_environment(deployment, process, options.checkout))
    out << "Environment=" << systemd_quote(entry) << '\n';
  out << "ExecStart=" << exec_start(process, options) << '\n'
      << "# SIGTERM stops a service cleanly (it deletes its DDS entities); a crash restarts it.\n"
      << "KillSignal=SIGTERM\n"
      << "TimeoutStopSec=5\n"
      << "Restart=on-failure\n"
      << "RestartSec=1\n"
      << "\n"
      << "[Install]\n"
      << "WantedBy=" << deployment.systemd.target << '\n';
  return {process.name + ".service", out.str()};
}

}  // namespace

std::string systemd_quote(const std::string& word) {
  std::string escaped;
  bool needs_quotes = word.empty();
  for (const char c : word) {
    if (c == '%' || c == '$') escaped += c;  // %% and $$: a literal % or $
    if (c == '"' || c == '\\') escaped += '\\';
    if (c == ' ' || c == '\t' || c == '"' || c == '\'' || c == '\\' || c == ';') needs_quotes = true;
    escaped += c;
  }
  return needs_quotes ? '"' + escaped + '"' : escaped;
}

std::vector<UnitFile> systemd_units(const DeployConfig& deployment, const SystemdUnitOptions& options) {
  std::vector<UnitFile> units{target_unit(deployment, options)};
  for (const ProcessSpec& process : deployment.processes)
    if (process.systemd.unit) units.push_back(service_unit(deployment, process, options));
  return units;
}

}  // namespace ilm
