#pragma once
// ilm-sim --gamecontroller ADDRESS:PORT: sends the GameController's packets of the sim's game script
// (sim::GameScriptPackets) by UDP to one IPv4 address, at the script's packet rate, on the
// simulation's clock: the chain from the referees' GameController to localization runs as on a
// field. Unicast only (the socket never broadcasts); tests and the default deployment send to
// 127.0.0.1 and a port of their own.

#include <cstdint>
#include <memory>
#include <string>

#include "ilm/gamecontroller/udp_socket.hpp"
#include "ilm/sim/game_script_packets.hpp"

namespace ilm {

struct UdpTarget {
  std::uint32_t address = 0;  ///< IPv4, host order
  int port = 0;
};
/// "a.b.c.d:port" -> the target; throws std::invalid_argument naming what is wrong.
UdpTarget parse_udp_target(const std::string& text);

class GamePacketSender {
 public:
  /// Throws std::invalid_argument for a bad target, std::runtime_error when no socket opens.
  GamePacketSender(const std::string& target, GameScript script);

  /// [ns] simulation time of the next packet.
  std::int64_t next_ns() const;
  /// Sends the packet due at next_ns() and moves on; false when the system refused it.
  bool send_next();
  /// Moves on to the first packet at or after `t_ns` without sending (a resumed run, sim_resume.hpp).
  void skip_to(std::int64_t t_ns) {
    while (next_ns() < t_ns) ++k_;
  }

  unsigned long long sent() const { return sent_; }
  unsigned long long failed() const { return failed_; }

 private:
  UdpTarget target_;
  sim::GameScriptPackets packets_;
  UdpSocket socket_;
  std::int64_t k_ = 0;
  unsigned long long sent_ = 0, failed_ = 0;
};

}  // namespace ilm
