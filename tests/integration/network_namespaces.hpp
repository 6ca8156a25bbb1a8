#pragma once
// A robot host and a laptop host on one machine (docs/deployments.md): two network namespaces
// joined by a veth pair. The veth is created inside the namespaces, so it never exists
// in the machine's own namespace; the addresses are the private test network 10.231.<subnet>.0/24,
// used by nothing else; both namespaces, and every process still running in them, are removed
// when the object goes (also when the test fails). A link cut and packet loss are iptables rules
// inside the namespaces (this kernel has no tc netem).

#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ilm::test {

/// Runs a shell command; its exit status (0 = success).
inline int shell(const std::string& command) {
  return std::system((command + " >/dev/null 2>&1").c_str());
}

/// The absolute path of `ip` (posix_spawn does not search PATH), or "" when iproute2 is missing.
inline std::string ip_binary() {
  for (const char* path : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"})
    if (access(path, X_OK) == 0) return path;
  return "";
}

/// Why two namespaces cannot be made here, or nothing when they can.
inline std::optional<std::string> namespaces_unavailable() {
  if (geteuid() != 0) return "needs root (network namespaces and iptables)";
  if (ip_binary().empty()) return "iproute2 (ip) is not installed";
  if (shell("command -v iptables") != 0) return "iptables is not installed";
  const std::string probe = "ilm-probe-" + std::to_string(getpid());
  if (shell("ip netns add " + probe) != 0)
    return "this kernel or container does not allow network namespaces";
  shell("ip netns del " + probe);
  return std::nullopt;
}

class HostPair {
 public:
  /// `subnet` in 1..254 picks 10.231.<subnet>.0/24: one per test, so that tests never share one.
  explicit HostPair(int subnet)
      : robot_("ilm-robot-" + std::to_string(subnet)),
        laptop_("ilm-laptop-" + std::to_string(subnet)),
        robot_address_("10.231." + std::to_string(subnet) + ".1"),
        laptop_address_("10.231." + std::to_string(subnet) + ".2") {
    remove();  // left by an earlier run that was killed
    const std::vector<std::string> steps = {
        "ip netns add " + robot_,
        "ip netns add " + laptop_,
        "ip link add veth_r netns " + robot_ + " type veth peer name veth_l netns " + laptop_,
        "ip -n " + robot_ + " addr add " + robot_address_ + "/24 dev veth_r",
        "ip -n " + laptop_ + " addr add " + laptop_address_ + "/24 dev veth_l",
        "ip -n " + robot_ + " link set lo up",
        "ip -n " + laptop_ + " link set lo up",
        "ip -n " + robot_ + " link set veth_r up",
        "ip -n " + laptop_ + " link set veth_l up"};
    for (const std::string& step : steps)
      if (shell(step) != 0) {
        remove();
        throw std::runtime_error("cannot build the two hosts: '" + step + "' failed");
      }
  }
  ~HostPair() { remove(); }
  HostPair(const HostPair&) = delete;
  HostPair& operator=(const HostPair&) = delete;

  const std::string& robot() const { return robot_; }
  const std::string& laptop() const { return laptop_; }
  const std::string& robot_address() const { return robot_address_; }
  const std::string& laptop_address() const { return laptop_address_; }

  /// Cuts the link both ways (every packet on the veth dropped) or restores it.
  void cut() { run_rules("-I", "-j DROP"); }
  void restore() { run_rules("-D", "-j DROP"); }
  /// Drops `probability` of the packets arriving on each side (so on each direction).
  void add_loss(double probability) {
    std::ostringstream rule;
    rule << "-m statistic --mode random --probability " << probability << " -j DROP";
    checked("ip netns exec " + robot_ + " iptables -A INPUT -i veth_r " + rule.str());
    checked("ip netns exec " + laptop_ + " iptables -A INPUT -i veth_l " + rule.str());
  }

  /// SIGKILL for every process in namespace `ns`.
  void kill_all(const std::string& ns) const {
    for (pid_t pid : pids_in(ns)) ::kill(pid, SIGKILL);
  }

  /// Process ids in namespace `ns` whose executable name (comm) is `name`.
  std::vector<pid_t> pids(const std::string& ns, const std::string& name) const {
    std::vector<pid_t> found;
    for (pid_t pid : pids_in(ns)) {
      std::ifstream comm("/proc/" + std::to_string(pid) + "/comm");
      std::string text;
      if (std::getline(comm, text) && text == name) found.push_back(pid);
    }
    return found;
  }

 private:
  void checked(const std::string& command) {
    if (shell(command) != 0) throw std::runtime_error("'" + command + "' failed");
  }
  void run_rules(const std::string& op, const std::string& target) {
    checked("ip netns exec " + robot_ + " iptables " + op + " INPUT -i veth_r " + target);
    checked("ip netns exec " + robot_ + " iptables " + op + " OUTPUT -o veth_r " + target);
    checked("ip netns exec " + laptop_ + " iptables " + op + " INPUT -i veth_l " + target);
    checked("ip netns exec " + laptop_ + " iptables " + op + " OUTPUT -o veth_l " + target);
  }
  static std::vector<pid_t> pids_in(const std::string& ns) {
    std::vector<pid_t> pids;
    FILE* pipe = popen(("ip netns pids " + ns + " 2>/dev/null").c_str(), "r");
    if (!pipe) return pids;
    for (int pid = 0; std::fscanf(pipe, "%d", &pid) == 1;) pids.push_back(pid);
    pclose(pipe);
    return pids;
  }
  /// Kills what still runs inside (a namespace with live processes outlives `ip netns del`).
  void remove() {
    for (const std::string& ns : {robot_, laptop_}) {
      kill_all(ns);
      shell("ip netns del " + ns);
    }
  }

  std::string robot_, laptop_, robot_address_, laptop_address_;
};

}  // namespace ilm::test
