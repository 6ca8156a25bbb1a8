#include "ilm/config/deploy_config.hpp"

#include <algorithm>
#include <filesystem>
#include <optional>
#include <set>

#include "yaml_reader.hpp"

namespace ilm {
namespace {

using config_detail::Bound;
using config_detail::read_integer;
using config_detail::read_number;
using config_detail::YamlMap;

std::vector<std::string> read_args(const YamlMap& map, const std::string& key) {
  std::vector<std::string> args;
  if (!map.has(key)) return args;
  const YAML::Node list = map.value(key);
  if (!list.IsSequence()) map.fail(key, "expected a list of strings, got " + config_detail::describe(list));
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].IsScalar()) map.fail(key, "element " + std::to_string(i) + " is not a string");
    args.push_back(list[i].Scalar());
  }
  return args;
}

SystemdProcessSpec read_systemd_process(const YamlMap& map) {
  map.reject_unknown_keys({"unit", "args", "out_dir"});
  SystemdProcessSpec s;
  if (map.has("unit")) s.unit = map.boolean("unit");
  s.args = read_args(map, "args");
  if (map.has("out_dir")) s.out_dir = map.text("out_dir");
  return s;
}

ProcessSpec read_process(const YamlMap& map) {
  map.reject_unknown_keys({"name", "command", "args", "dds", "pass_out_dir", "may_exit", "restart",
                           "max_restarts", "start_delay", "member", "nice", "launch", "description",
                           "systemd", "terminal", "component"});
  ProcessSpec p;
  if (!map.has("command")) map.fail("command", "is required (a service such as ilm-solver, or a path)");
  p.command = map.text("command");
  p.name = map.has("name") ? map.text("name") : std::filesystem::path(p.command).filename().string();
  p.args = read_args(map, "args");
  if (map.has("dds")) p.dds = map.boolean("dds");
  if (map.has("pass_out_dir")) p.pass_out_dir = map.boolean("pass_out_dir");
  if (map.has("may_exit")) p.may_exit = map.boolean("may_exit");
  if (map.has("terminal")) p.terminal = map.boolean("terminal");
  if (map.has("restart")) {
    const std::string policy = map.text("restart");
    if (policy == "never")
      p.restart = RestartPolicy::Never;
    else if (policy == "on-failure")
      p.restart = RestartPolicy::OnFailure;
    else
      map.fail("restart", "unknown value '" + policy + "', expected one of never, on-failure");
  }
  read_integer(map, "max_restarts", 0, 1000, p.max_restarts);
  read_number(map, "start_delay", 0.0, Bound::AtLeast, p.start_delay);
  if (map.has("member")) p.member = map.text("member");
  if (map.has("nice")) {
    int niceness = 0;
    read_integer(map, "nice", -20, 19, niceness);
    p.nice = niceness;
  }
  if (map.has("launch")) p.launch = map.boolean("launch");
  if (map.has("description")) p.description = map.text("description");
  if (map.has("systemd")) p.systemd = read_systemd_process(map.map("systemd"));
  if (map.has("component")) {
    p.component = map.text("component");
    if (p.component.empty() || p.component.find_first_of(" \t-/") != std::string::npos)
      map.fail("component", "expected a component's name (perception, solver, amcl, fusion, gamecontroller)");
  }
  if (!p.systemd.out_dir.empty() && !p.pass_out_dir)
    map.fail("systemd", "out_dir is for processes with pass_out_dir: true");
  return p;
}

SecuritySpec read_security(const YamlMap& map) {
  map.reject_unknown_keys({"enabled", "dir", "scope", "team", "member"});
  SecuritySpec s;
  if (map.has("enabled")) s.enabled = map.boolean("enabled");
  if (map.has("dir")) s.dir = map.text("dir");
  if (map.has("scope")) s.scope = map.text("scope");
  if (map.has("team")) s.team = map.text("team");
  if (map.has("member")) s.member = map.text("member");
  if (s.scope != "team" && s.scope != "all")
    map.fail("scope", "unknown value '" + s.scope + "', expected team or all");
  if (!s.enabled) return s;
  if (s.dir.empty()) map.fail("dir", "is required when enabled (deploy/security/make-certs.sh's output)");
  if (s.team.empty()) map.fail("team", "is required when enabled (the team's partition)");
  return s;
}

SystemdTargetSpec read_systemd_target(const YamlMap& map) {
  map.reject_unknown_keys({"target", "description"});
  SystemdTargetSpec s;
  if (map.has("target")) s.target = map.text("target");
  if (map.has("description")) s.description = map.text("description");
  if (!s.target.empty() && std::filesystem::path(s.target).extension() != ".target")
    map.fail("target", "must name a systemd target (NAME.target), got '" + s.target + "'");
  return s;
}

}  // namespace

DeployConfig load_deploy_config(const std::string& path) {
  const YamlMap root(config_detail::load_yaml_file(path), path, "");
  root.reject_unknown_keys(
      {"name", "domain", "duration", "dds_profiles", "security", "systemd", "compose", "processes"});
  DeployConfig d;
  d.name = root.has("name") ? root.text("name") : std::filesystem::path(path).stem().string();
  read_integer(root, "domain", 0, 232, d.domain);
  read_number(root, "duration", 0.0, Bound::AtLeast, d.duration);
  if (root.has("dds_profiles")) {
    d.dds_profiles = root.text("dds_profiles");
    if (d.dds_profiles.empty())
      root.fail("dds_profiles", "is empty (leave the key out for the loopback default)");
  }
  if (root.has("security")) d.security = read_security(root.map("security"));
  if (root.has("compose")) d.compose = root.boolean("compose");
  if (root.has("systemd")) d.systemd = read_systemd_target(root.map("systemd"));
  if (d.systemd.target.empty()) d.systemd.target = "ilm-" + d.name + ".target";
  if (d.systemd.description.empty())
    d.systemd.description = "ILM localization: the " + d.name + " deployment";
  if (!root.has("processes") || !root.value("processes").IsSequence() || root.value("processes").size() == 0)
    root.fail("processes", "expected a non-empty list of processes");
  const YAML::Node list = root.value("processes");
  std::set<std::string> names;
  std::string terminal;  // the process that has the launcher's terminal, if any
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlMap entry(list[i], path, "processes[" + std::to_string(i) + "]");
    ProcessSpec p = read_process(entry);
    if (!names.insert(p.name).second) entry.fail("name", "'" + p.name + "' is used by another process");
    if (d.security.enabled && p.dds && p.member.empty() && d.security.member.empty())
      entry.fail("member", "is required with security enabled (or set security.member)");
    if (p.terminal && !terminal.empty())
      entry.fail("terminal", "only one process can have the terminal, and '" + terminal + "' has it");
    if (p.terminal) terminal = p.name;
    d.processes.push_back(std::move(p));
  }
  if (launched_processes(d).empty()) root.fail("processes", "has no process with launch: true");
  if (d.compose) compose_components(d, path);
  return d;
}

void compose_components(DeployConfig& deployment, const std::string& path) {
  std::size_t index = 0;  // of the process under way, for the errors
  const auto fail = [&](const std::string& key, const std::string& reason) {
    throw ConfigError(path, "processes[" + std::to_string(index) + "]." + key, reason);
  };
  ProcessSpec node;
  node.name = kComposedProcessName;
  node.command = kComposedProcessName;
  node.max_restarts = 0;
  std::vector<ProcessSpec> out;
  std::set<std::string> components;
  std::string names;
  std::optional<std::size_t> node_at;  // the node's place in `out`: the first component's
  for (; index < deployment.processes.size(); ++index) {
    ProcessSpec& p = deployment.processes[index];
    if (p.component.empty() || !p.launch) {
      if (p.name == node.name) fail("name", "'" + p.name + "' is the composed process's name");
      out.push_back(std::move(p));
      continue;
    }
    if (!p.dds) fail("dds", "a component is a DDS process");
    if (p.pass_out_dir) fail("pass_out_dir", "a component gets no run folder (run it as its own process)");
    if (p.terminal) fail("terminal", "a component cannot have the terminal (run it as its own process)");
    if (p.may_exit) fail("may_exit", "a component ends the whole node (run it as its own process)");
    if (!p.systemd.args.empty()) fail("systemd", "args of a component's unit have no unit to go to");
    if (!components.insert(p.component).second)
      fail("component", "'" + p.component + "' is composed twice (one of each per node)");
    if (!node_at) {
      node_at = out.size();
      out.emplace_back();
      node.start_delay = p.start_delay;
      node.member = p.member;
      node.nice = p.nice;
      node.systemd.unit = false;
    } else {
      if (p.member != node.member)
        fail("member", "differs from the other components' (one process, one identity)");
      if (p.nice != node.nice) fail("nice", "differs from the other components' (one process, one niceness)");
    }
    if (p.restart == RestartPolicy::OnFailure) node.restart = RestartPolicy::OnFailure;
    node.max_restarts = std::max(node.max_restarts, p.max_restarts);
    node.systemd.unit = node.systemd.unit || p.systemd.unit;
    node.args.push_back(p.component);
    node.args.insert(node.args.end(), p.args.begin(), p.args.end());
    names += (names.empty() ? "" : ", ") + p.name;
  }
  if (!node_at) throw ConfigError(path, "compose", "is true but no launched process names a component");
  node.description = "the robot's components in one process (ilm-node): " + names;
  out[*node_at] = std::move(node);
  deployment.processes = std::move(out);
}

std::vector<ProcessSpec> launched_processes(const DeployConfig& deployment) {
  std::vector<ProcessSpec> out;
  for (const ProcessSpec& p : deployment.processes)
    if (p.launch) out.push_back(p);
  return out;
}

std::vector<std::string> launch_arguments(const DeployConfig& deployment, const ProcessSpec& process,
                                          int domain, const std::string& out_dir) {
  std::vector<std::string> args;
  if (process.dds) args.insert(args.end(), {"--domain", std::to_string(domain)});
  if (process.dds && !deployment.dds_profiles.empty())
    args.insert(args.end(), {"--dds-profiles", deployment.dds_profiles});
  if (process.pass_out_dir) args.insert(args.end(), {"--out", out_dir});
  args.insert(args.end(), process.args.begin(), process.args.end());
  return args;
}

std::vector<std::string> security_environment(const DeployConfig& deployment, const ProcessSpec& process,
                                              const std::filesystem::path& root) {
  const SecuritySpec& security = deployment.security;
  if (!process.dds || !security.enabled) return {};
  const std::filesystem::path dir = security.dir;
  return {"ILM_DDS_SECURITY_DIR=" + (dir.is_absolute() ? dir : root / dir).lexically_normal().string(),
          "ILM_DDS_SECURITY_MEMBER=" + (process.member.empty() ? security.member : process.member),
          "ILM_DDS_SECURITY_SCOPE=" + security.scope, "ILM_TEAM=" + security.team};
}

}  // namespace ilm
