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
#include "discovery_server.hpp"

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
    return std::make_unique<ilm::DiscoveryServer>(context.options().domain, context.options().profiles, port);
  });
}
