#include "gamecontroller_component.hpp"

#include <memory>
#include <stdexcept>
#include <string>

#include "gamecontroller_service.hpp"

namespace ilm {
namespace {

/// The command line's values, kept until the service is made from them.
struct GameControllerCommandLine {
  GameControllerAppConfig config;
  GameControllerOptions options;
  std::string return_address;
};

}  // namespace

dds::Component gamecontroller_component() {
  dds::Component component;
  component.name = "gamecontroller";
  component.spec = {
      "ILM GameController bridge: GameController packets -> game_state, fused_state -> "
      "return packets.",
      "robot whose game state to publish and whose fused pose to return"};
  component.process_name = "ilm-gamecontroller";
  component.declare = [](CLI::App& cli) -> dds::ServiceFactory {
    auto command_line = std::make_shared<GameControllerCommandLine>();
    GameControllerCommandLine& o = *command_line;
    cli.add_option("--team", o.config.team_number, "this robot's team number in the GameController (1..254)")
        ->required();
    cli.add_option("--player", o.config.player_number, "this robot's player number (1..20)")->required();
    cli.add_option("--listen-address", o.options.listen_address,
                   "IPv4 address to receive on (a field: 0.0.0.0 for the controller's broadcasts)")
        ->capture_default_str();
    cli.add_option("--port", o.options.port, "UDP port the GameController sends to")
        ->check(CLI::Range(0, 65535))
        ->capture_default_str();
    cli.add_option("--return-address", o.return_address,
                   "IPv4 address of the return packets (default: the GameController's, once heard)");
    cli.add_option("--return-port", o.options.return_port, "UDP port of the return packets")
        ->check(CLI::Range(1, 65535))
        ->capture_default_str();
    cli.add_option("--silence-timeout", o.config.silence_timeout,
                   "[s] without a packet for our team: the GameController is reported silent")
        ->capture_default_str();
    cli.add_option("--return-period", o.config.return_period, "[s] between two return packets")
        ->capture_default_str();
    return [command_line](dds::ServiceContext& context) -> std::unique_ptr<dds::ServiceApplication> {
      GameControllerAppConfig config = command_line->config;
      GameControllerOptions options = command_line->options;
      const std::string& return_address = command_line->return_address;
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
      return std::make_unique<GameControllerService>(context.participant(), context.options(), config,
                                                     options, std::move(socket));
    };
  };
  return component;
}

}  // namespace ilm
