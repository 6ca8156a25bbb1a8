#include "discovery_server.hpp"

#include <spdlog/spdlog.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <stdexcept>

#include "ilm/dds/host_network.hpp"
#include "ilm/dds/participant.hpp"

namespace ilm {

namespace fdds = eprosima::fastdds::dds;

DiscoveryServer::DiscoveryServer(int domain, const std::string& profiles, int port) {
  dds::HostNetwork network = dds::host_network_from_environment();
  if (network.address.empty()) throw std::runtime_error("set ILM_DDS_ADDRESS to the address to serve on");
  network.peers.clear();
  network.discovery_server.reset();
  fdds::DomainParticipantQos qos = dds::load_participant_qos(profiles);
  dds::apply_host_network(qos, network, profiles);
  dds::make_discovery_server(qos, network.address, port);
  qos.name("ilm-discovery-server");
  server_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(domain), qos);
  if (!server_) throw std::runtime_error("cannot create the discovery server on " + network.address);
  spdlog::info("discovery server on {}:{} (domain {})", network.address, port, domain);
}

DiscoveryServer::~DiscoveryServer() {
  fdds::DomainParticipantFactory::get_instance()->delete_participant(server_);
}

}  // namespace ilm
