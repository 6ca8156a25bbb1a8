#include "game_packet_sender.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "ilm/sim/simulated_robot.hpp"

namespace ilm {

UdpTarget parse_udp_target(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos)
    throw std::invalid_argument("'" + text + "' is not ADDRESS:PORT (e.g. 127.0.0.1:3838)");
  const std::optional<std::uint32_t> address = parse_ipv4(text.substr(0, colon));
  if (!address) throw std::invalid_argument("'" + text.substr(0, colon) + "' is not a dotted IPv4 address");
  const std::string port_text = text.substr(colon + 1);
  int port = 0;
  try {
    std::size_t used = 0;
    port = std::stoi(port_text, &used);
    if (used != port_text.size()) throw std::invalid_argument("trailing characters");
  } catch (const std::exception&) {
    throw std::invalid_argument("'" + port_text + "' is not a port number");
  }
  if (port < 1 || port > 65535) throw std::invalid_argument("port " + port_text + " is not in 1..65535");
  return {*address, port};
}

namespace {

/// The local address to send from: loopback for a loopback target (never leaves the host).
std::string source_address_for(std::uint32_t target) {
  return (target >> 24) == 127 ? "127.0.0.1" : "0.0.0.0";
}

}  // namespace

GamePacketSender::GamePacketSender(const std::string& target, GameScript script)
    : target_(parse_udp_target(target)),
      packets_(std::move(script)),
      socket_(source_address_for(target_.address), 0) {}

std::int64_t GamePacketSender::next_ns() const {
  return sim::tick_ns(k_, packets_.script().packet_rate);
}

bool GamePacketSender::send_next() {
  const double t = static_cast<double>(next_ns()) * 1e-9;
  const std::vector<std::uint8_t> bytes =
      gamecontroller::encode(packets_.at(t, static_cast<std::uint8_t>(k_)));
  ++k_;
  if (socket_.send_to(target_.address, target_.port, bytes.data(), bytes.size())) {
    ++sent_;
    return true;
  }
  if (failed_++ == 0)
    spdlog::warn("the GameController packet to {}:{} was refused (further failures are counted)",
                 ipv4_to_string(target_.address), target_.port);
  return false;
}

}  // namespace ilm
