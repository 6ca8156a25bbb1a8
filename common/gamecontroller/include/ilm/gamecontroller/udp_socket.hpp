#pragma once
// The GameController's UDP socket, plain POSIX: bound to one IPv4 address and port, read without
// blocking, and used to send the return packets. It never sets SO_BROADCAST, so a send to a
// broadcast address fails instead of going out on the network.
// ilm-gamecontroller receives on it and answers; ilm-sim --gamecontroller sends a script's packets.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace ilm {

/// "a.b.c.d" -> the address in host order; nullopt when it is not a dotted IPv4 address.
std::optional<std::uint32_t> parse_ipv4(const std::string& text);
std::string ipv4_to_string(std::uint32_t address);

class UdpSocket {
 public:
  /// Binds `address`:`port` (port 0: one the kernel picks). SO_REUSEADDR is set, so that on a robot
  /// another listener of the GameController's broadcasts (the behaviour) can bind the same port.
  /// Throws std::runtime_error naming the address and the system's reason.
  UdpSocket(const std::string& address, int port);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  struct Datagram {
    std::size_t size = 0;      ///< its real size, also when larger than the buffer (only that much is read)
    std::uint32_t sender = 0;  ///< IPv4, host order
    int sender_port = 0;
  };
  /// The next waiting datagram, without blocking; nullopt when none waits.
  std::optional<Datagram> receive(std::uint8_t* buffer, std::size_t capacity);
  /// Sends one datagram; false when the system refused it (a broadcast address, no route).
  bool send_to(std::uint32_t address, int port, const std::uint8_t* bytes, std::size_t size);
  /// The port it is bound to.
  int port() const { return port_; }

 private:
  int fd_ = -1;
  int port_ = 0;
};

}  // namespace ilm
