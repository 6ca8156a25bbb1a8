// ilm-discovery-server: the team network's Fast DDS discovery server (issue 6), for deployments
// with config/dds/two_host_discovery.xml. Every client (each process of a robot or a laptop) finds
// the others through it, so a team needs to know one address instead of a list of peers.
//
//   ILM_DDS_ADDRESS=10.0.0.20 ilm-discovery-server [--port 11811] [--domain N] [--dds-profiles FILE]
//
// Listens only on ILM_DDS_ADDRESS, like the clients: a server on every interface answers a client
// of its own host on 127.0.0.1, and that client never discovers it (NETWORK.md). Why not
// `fastdds discovery`: that is a Python wrapper whose pid is not the server's, and it cannot bind
// the server to one interface without an XML file of its own.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "ilm/dds/host_network.hpp"
#include "ilm/dds/participant.hpp"
#include "ilm/dds/shutdown.hpp"

namespace fdds = eprosima::fastdds::dds;

int main(int argc, char** argv) {
  ilm::dds::ShutdownSignal shutdown;  // before any thread exists
  CLI::App cli{"Fast DDS discovery server for a team network (config/dds/two_host_discovery.xml)."};
  int domain = 0, port = 11811;
  std::string profiles = std::string(ILM_SOURCE_DIR) + "/config/dds/two_host_discovery.xml";
  cli.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->envname("ILM_DDS_DOMAIN");
  cli.add_option("--port", port, "UDP port the clients name in ILM_DDS_DISCOVERY_SERVER")
      ->check(CLI::Range(1, 65535));
  cli.add_option("--dds-profiles", profiles, "participant file (lease, transport)")
      ->envname("ILM_DDS_PROFILES");
  CLI11_PARSE(cli, argc, argv);
  spdlog::set_default_logger(spdlog::stderr_color_mt("ilm-discovery-server"));
  try {
    ilm::dds::HostNetwork network = ilm::dds::host_network_from_environment();
    if (network.address.empty()) throw std::runtime_error("set ILM_DDS_ADDRESS to the address to serve on");
    network.peers.clear();
    network.discovery_server.reset();
    fdds::DomainParticipantQos qos = ilm::dds::load_participant_qos(profiles);
    ilm::dds::apply_host_network(qos, network, profiles);
    ilm::dds::make_discovery_server(qos, network.address, port);
    qos.name("ilm-discovery-server");
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipant* server = factory->create_participant(static_cast<fdds::DomainId_t>(domain), qos);
    if (!server) throw std::runtime_error("cannot create the discovery server on " + network.address);
    spdlog::info("discovery server on {}:{} (domain {})", network.address, port, domain);
    while (!shutdown.wait_for(std::chrono::milliseconds(500))) {
    }
    factory->delete_participant(server);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
