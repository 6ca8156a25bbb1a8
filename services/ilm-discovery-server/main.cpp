// ilm-discovery-server: the team network's Fast DDS discovery server, for deployments
// with config/dds/two_host_discovery.xml. Every client (each process of a robot or a laptop) finds
// the others through it, so a team needs to know one address instead of a list of peers.
//
//   ILM_DDS_ADDRESS=10.0.0.20 ilm-discovery-server [--port 11811] [--domain N] [--dds-profiles FILE]
//
// Listens only on ILM_DDS_ADDRESS, like the clients: a server on every interface answers a client
// of its own host on 127.0.0.1, and that client never discovers it. Why not
// `fastdds discovery`: that is a Python wrapper whose pid is not the server's, and it cannot bind
// the server to one interface without an XML file of its own. A service of the shared skeleton
// (ilm/dds/service.hpp) with a participant of its own kind: a server, not a client.
#include <spdlog/spdlog.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <stdexcept>

#include "ilm/dds/host_network.hpp"
#include "ilm/dds/service.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;

/// The server participant, from the profile's QoS bound to ILM_DDS_ADDRESS, until a signal.
class DiscoveryServer : public ilm::dds::ServiceApplication {
 public:
  DiscoveryServer(int domain, const std::string& profiles, int port) {
    ilm::dds::HostNetwork network = ilm::dds::host_network_from_environment();
    if (network.address.empty()) throw std::runtime_error("set ILM_DDS_ADDRESS to the address to serve on");
    network.peers.clear();
    network.discovery_server.reset();
    fdds::DomainParticipantQos qos = ilm::dds::load_participant_qos(profiles);
    ilm::dds::apply_host_network(qos, network, profiles);
    ilm::dds::make_discovery_server(qos, network.address, port);
    qos.name("ilm-discovery-server");
    server_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
        static_cast<fdds::DomainId_t>(domain), qos);
    if (!server_) throw std::runtime_error("cannot create the discovery server on " + network.address);
    spdlog::info("discovery server on {}:{} (domain {})", network.address, port, domain);
  }
  ~DiscoveryServer() override { fdds::DomainParticipantFactory::get_instance()->delete_participant(server_); }
  DiscoveryServer(const DiscoveryServer&) = delete;
  DiscoveryServer& operator=(const DiscoveryServer&) = delete;

 private:
  fdds::DomainParticipant* server_ = nullptr;
};

}  // namespace

int main(int argc, char** argv) {
  ilm::dds::ServiceOptions defaults;
  defaults.process_name = "ilm-discovery-server";
  defaults.profiles = std::string(ILM_SOURCE_DIR) + "/config/dds/two_host_discovery.xml";
  ilm::dds::ServiceSpec spec{
      "Fast DDS discovery server for a team network (config/dds/two_host_discovery.xml).", ""};
  spec.process_name_option = false;
  spec.duration_option = false;
  ilm::dds::Service service(spec, defaults);
  service.cli().get_option("--dds-profiles")->description("participant file (lease, transport)");
  int port = 11811;
  service.cli()
      .add_option("--port", port, "UDP port the clients name in ILM_DDS_DISCOVERY_SERVER")
      ->check(CLI::Range(1, 65535));
  return service.run(argc, argv, [&](ilm::dds::ServiceContext& context) {
    return std::make_unique<DiscoveryServer>(context.options().domain, context.options().profiles, port);
  });
}
