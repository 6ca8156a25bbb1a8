// ilm-gamecontroller: the RoboCup GameController's packets (RoboCupGameControlData 18 and 19, UDP
// port 3838) -> `game_state` of one robot, and its fused pose -> the return packets (RGrt 4, port
// 3939), with `health` (docs/services.md, "ilm-gamecontroller").
//
//   ilm-gamecontroller --team N --player N [--listen-address A] [--port P] [--return-address A]
//                      [--return-port P] [--silence-timeout S] [--return-period S]
//                      [--domain N] [--robot-id ID] [--dds-profiles FILE] [--duration S] [--process-name
//                      NAME]
//
// The default listen address is 127.0.0.1, like every other socket of the project; on a field the
// GameController broadcasts, so a robot there binds 0.0.0.0 (README, "A real GameController").
#include <memory>
#include <stdexcept>

#include "gamecontroller_service.hpp"

int main(int argc, char** argv) {
  using namespace ilm;
  ilm::dds::ServiceOptions defaults;
  defaults.process_name = "ilm-gamecontroller";
  ilm::dds::Service service(
      {"ILM GameController bridge: GameController packets -> game_state, fused_state -> "
       "return packets.",
       "robot whose game state to publish and whose fused pose to return"},
      defaults);
  CLI::App& cli = service.cli();
  GameControllerAppConfig config;
  GameControllerOptions options;
  cli.add_option("--team", config.team_number, "this robot's team number in the GameController (1..254)")
      ->required();
  cli.add_option("--player", config.player_number, "this robot's player number (1..20)")->required();
  cli.add_option("--listen-address", options.listen_address,
                 "IPv4 address to receive on (a field: 0.0.0.0 for the controller's broadcasts)")
      ->capture_default_str();
  cli.add_option("--port", options.port, "UDP port the GameController sends to")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  std::string return_address;
  cli.add_option("--return-address", return_address,
                 "IPv4 address of the return packets (default: the GameController's, once heard)");
  cli.add_option("--return-port", options.return_port, "UDP port of the return packets")
      ->check(CLI::Range(1, 65535))
      ->capture_default_str();
  cli.add_option("--silence-timeout", config.silence_timeout,
                 "[s] without a packet for our team: the GameController is reported silent")
      ->capture_default_str();
  cli.add_option("--return-period", config.return_period, "[s] between two return packets")
      ->capture_default_str();
  return service.run(argc, argv, [&](ilm::dds::ServiceContext& context) {
    // Every setting checked, and the socket bound, before any DDS traffic (a port in use fails here).
    if (!return_address.empty()) {
      config.return_address = parse_ipv4(return_address);
      if (!config.return_address)
        throw std::runtime_error("--return-address '" + return_address + "': not an IPv4 address");
      options.return_address = return_address;
    }
    if (const std::string error = config.validate(); !error.empty())
      throw std::runtime_error("invalid setting: " + error);
    auto socket = std::make_unique<UdpSocket>(options.listen_address, options.port);
    return std::make_unique<GameControllerService>(context.participant(), context.options(), config, options,
                                                   std::move(socket));
  });
}
