#pragma once
// Where a participant's traffic goes when the robot and the solver run on different hosts
// (a robot and a laptop). The QoS of a two-host deployment lives in config/dds/two_host.xml or
// two_host_discovery.xml; the addresses do not, because they differ per robot and laptop: they
// come from the environment, so that one profile file serves every machine of a team.
//
//   ILM_DDS_ADDRESS           this host's address: the only interface the participant uses, its
//                             unicast locators (metatraffic and user data) and its first peer
//   ILM_DDS_PEERS             the other hosts' addresses, comma-separated (initial peers)
//   ILM_DDS_DISCOVERY_SERVER  IP:PORT of the team's discovery server (two_host_discovery.xml)
//
//   ILM_DDS_ADDRESS_WAIT      [s] how long to wait at start for that address's interface (30)
//
// A profile that names no interface (no interfaceWhiteList on its UDPv4 transport) is a two-host
// profile, and a participant refuses to start from it without ILM_DDS_ADDRESS: Fast DDS would
// otherwise use every interface of the machine.

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <optional>
#include <string>
#include <vector>

namespace ilm::dds {

struct HostNetwork {
  std::string address;             ///< dotted IPv4; empty: take the profile's as it is
  std::vector<std::string> peers;  ///< dotted IPv4
  struct Server {
    std::string address;
    int port = 11811;
  };
  std::optional<Server> discovery_server;
  /// [s] how long a participant waits for the interface with `address` to be up and running
  /// (ILM_DDS_ADDRESS_WAIT; default 30): a robot's services may start before its network.
  double interface_wait_s = 30.0;
};

enum class InterfaceState { Missing, NotRunning, Running };

/// Whether an interface of this host carries the IPv4 `address`, and whether it is up and running
/// (IFF_UP and IFF_RUNNING). Fast DDS drops a whitelisted interface that is not running when the
/// participant is created, for good ("All whitelist interfaces were filtered out"): a veth is
/// running only a while after `ip link set up`, and a participant created before that never
/// communicates.
InterfaceState interface_state(const std::string& address);

/// Returns once interface_state(address) is Running; throws std::runtime_error after `timeout_s`.
void wait_for_interface(const std::string& address, double timeout_s);

/// Parses the three values (any may be empty); ILM_DDS_ADDRESS_WAIT is read by
/// host_network_from_environment only. Throws std::invalid_argument naming the variable
/// and the reason: not an IPv4 address, a bad port, a peer list with an empty entry.
HostNetwork parse_host_network(const std::string& address, const std::string& peers,
                               const std::string& discovery_server);

/// The same from ILM_DDS_ADDRESS, ILM_DDS_PEERS and ILM_DDS_DISCOVERY_SERVER.
HostNetwork host_network_from_environment();

/// The GUID prefix every ILM discovery server uses (Fast DDS's default for server id 0), so that
/// clients need only its address.
const char* discovery_server_prefix();

/// Turns a participant bound to `address` (apply_host_network) into the discovery server that
/// clients reach at address:port, with discovery_server_prefix().
void make_discovery_server(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& address,
                           int port);

/// Binds the participant of `profiles_path` (named in errors) to `network`: the UDPv4 transports
/// get the address as their only interface, the unicast locators move to it, the initial peers
/// become the address and the peers, and with a discovery server the participant becomes its
/// client. Throws std::runtime_error when the profile names no interface and `network` no address.
void apply_host_network(eprosima::fastdds::dds::DomainParticipantQos& qos, const HostNetwork& network,
                        const std::string& profiles_path);

}  // namespace ilm::dds
