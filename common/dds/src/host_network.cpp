#include "ilm/dds/host_network.hpp"

#include <arpa/inet.h>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace ilm::dds {
namespace {

using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

bool is_ipv4(const std::string& text) {
  in_addr parsed{};
  return inet_pton(AF_INET, text.c_str(), &parsed) == 1;
}

std::string checked_ipv4(const std::string& text, const char* variable) {
  if (!is_ipv4(text))
    throw std::invalid_argument(std::string(variable) + "='" + text + "': not a dotted IPv4 address");
  return text;
}

/// A UDPv4 locator on `address`; port 0 lets Fast DDS derive the RTPS well-known ports from the
/// domain and participant ids, as for the profiles' own locators.
Locator_t udp_locator(const std::string& address, uint32_t port = 0) {
  Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(locator, address);
  locator.port = port;
  return locator;
}

bool names_an_interface(const eprosima::fastdds::dds::DomainParticipantQos& qos) {
  for (const auto& transport : qos.transport().user_transports)
    if (auto udp = std::dynamic_pointer_cast<UDPv4TransportDescriptor>(transport);
        udp && !udp->interfaceWhiteList.empty())
      return true;
  return false;
}

}  // namespace

InterfaceState interface_state(const std::string& address) {
  in_addr wanted{};
  if (inet_pton(AF_INET, address.c_str(), &wanted) != 1) return InterfaceState::Missing;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return InterfaceState::Missing;
  InterfaceState state = InterfaceState::Missing;
  for (const ifaddrs* entry = list; entry; entry = entry->ifa_next) {
    if (!entry->ifa_addr || entry->ifa_addr->sa_family != AF_INET) continue;
    const auto* ipv4 = reinterpret_cast<const sockaddr_in*>(entry->ifa_addr);
    if (std::memcmp(&ipv4->sin_addr, &wanted, sizeof wanted) != 0) continue;
    const bool running = (entry->ifa_flags & IFF_UP) && (entry->ifa_flags & IFF_RUNNING);
    state = running ? InterfaceState::Running : InterfaceState::NotRunning;
    break;
  }
  freeifaddrs(list);
  return state;
}

void wait_for_interface(const std::string& address, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  bool told = false;
  for (InterfaceState state; (state = interface_state(address)) != InterfaceState::Running;) {
    if (std::chrono::steady_clock::now() >= deadline)
      throw std::runtime_error("ILM_DDS_ADDRESS=" + address + ": " +
                               (state == InterfaceState::Missing
                                    ? "no network interface of this host has this address"
                                    : "the interface with this address is not up (no carrier)") +
                               " after " + std::to_string(static_cast<int>(timeout_s)) + " s");
    if (!told) spdlog::info("waiting for the network interface with {} to come up", address);
    told = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

HostNetwork parse_host_network(const std::string& address, const std::string& peers,
                               const std::string& discovery_server) {
  HostNetwork network;
  if (!address.empty()) network.address = checked_ipv4(address, "ILM_DDS_ADDRESS");
  if (!peers.empty()) {
    std::stringstream list(peers);
    for (std::string peer; std::getline(list, peer, ',');) {
      if (peer.empty()) throw std::invalid_argument("ILM_DDS_PEERS='" + peers + "': empty entry");
      network.peers.push_back(checked_ipv4(peer, "ILM_DDS_PEERS"));
    }
  }
  if (!discovery_server.empty()) {
    const auto colon = discovery_server.rfind(':');
    HostNetwork::Server server;
    server.address = checked_ipv4(discovery_server.substr(0, colon), "ILM_DDS_DISCOVERY_SERVER");
    if (colon != std::string::npos) {
      const std::string port = discovery_server.substr(colon + 1);
      char* end = nullptr;
      const long value = std::strtol(port.c_str(), &end, 10);
      if (port.empty() || *end != '\0' || value < 1 || value > 65535)
        throw std::invalid_argument("ILM_DDS_DISCOVERY_SERVER='" + discovery_server +
                                    "': the port must be 1..65535");
      server.port = static_cast<int>(value);
    }
    network.discovery_server = server;
  }
  return network;
}

HostNetwork host_network_from_environment() {
  auto value = [](const char* name) {
    const char* text = std::getenv(name);
    return std::string(text ? text : "");
  };
  HostNetwork network =
      parse_host_network(value("ILM_DDS_ADDRESS"), value("ILM_DDS_PEERS"), value("ILM_DDS_DISCOVERY_SERVER"));
  if (const std::string wait = value("ILM_DDS_ADDRESS_WAIT"); !wait.empty()) {
    char* end = nullptr;
    network.interface_wait_s = std::strtod(wait.c_str(), &end);
    if (*end != '\0' || !(network.interface_wait_s >= 0.0))
      throw std::invalid_argument("ILM_DDS_ADDRESS_WAIT='" + wait + "': expected seconds >= 0");
  }
  return network;
}

const char* discovery_server_prefix() {
  return "44.53.00.5f.45.50.52.4f.53.49.4d.41";
}

void make_discovery_server(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& address,
                           int port) {
  auto& builtin = qos.wire_protocol().builtin;
  builtin.discovery_config.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::SERVER;
  std::istringstream(discovery_server_prefix()) >> qos.wire_protocol().prefix;
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(udp_locator(address, static_cast<uint32_t>(port)));
  builtin.initialPeersList.clear();
  builtin.discovery_config.m_DiscoveryServers.clear();
}

void apply_host_network(eprosima::fastdds::dds::DomainParticipantQos& qos, const HostNetwork& network,
                        const std::string& profiles_path) {
  if (network.address.empty()) {
    if (!names_an_interface(qos))
      throw std::runtime_error(profiles_path +
                               ": this two-host profile takes its address from the environment; set "
                               "ILM_DDS_ADDRESS to this host's address (and ILM_DDS_PEERS or "
                               "ILM_DDS_DISCOVERY_SERVER)");
    if (!network.peers.empty() || network.discovery_server)
      throw std::runtime_error("ILM_DDS_PEERS or ILM_DDS_DISCOVERY_SERVER is set but ILM_DDS_ADDRESS is not");
    return;
  }
  wait_for_interface(network.address, network.interface_wait_s);
  // Copies, not the descriptors themselves: those are shared with the loaded XML profiles.
  for (auto& transport : qos.transport().user_transports)
    if (auto udp = std::dynamic_pointer_cast<UDPv4TransportDescriptor>(transport)) {
      auto bound = std::make_shared<UDPv4TransportDescriptor>(*udp);
      bound->interfaceWhiteList = {network.address};
      transport = bound;
    }
  if (!names_an_interface(qos))
    throw std::runtime_error(profiles_path +
                             ": the participant profile has no UDPv4 user transport to bind to " +
                             network.address);

  auto& builtin = qos.wire_protocol().builtin;
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(udp_locator(network.address));
  qos.wire_protocol().default_unicast_locator_list.clear();
  qos.wire_protocol().default_unicast_locator_list.push_back(udp_locator(network.address));
  builtin.initialPeersList.clear();
  if (network.discovery_server) {
    // A client talks only to its server: no initial peers, no multicast.
    eprosima::fastdds::rtps::RemoteServerAttributes server;
    server.ReadguidPrefix(discovery_server_prefix());
    server.metatrafficUnicastLocatorList.push_back(udp_locator(
        network.discovery_server->address, static_cast<uint32_t>(network.discovery_server->port)));
    builtin.discovery_config.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
    builtin.discovery_config.m_DiscoveryServers.clear();
    builtin.discovery_config.m_DiscoveryServers.push_back(server);
    return;
  }
  // This host's own processes are peers too: they find each other through the same address.
  builtin.initialPeersList.push_back(udp_locator(network.address));
  for (const std::string& peer : network.peers) builtin.initialPeersList.push_back(udp_locator(peer));
}

}  // namespace ilm::dds
