#pragma once
// The test's side of ilm-gamecontroller's UDP conversation: a socket on 127.0.0.1 (never a
// broadcast), sending to the service's game port and receiving its return packets. Each test's game
// port comes from its DDS domain (game_port()), so that no two tests share one.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <vector>

namespace ilm::test {

/// ilm-gamecontroller's game port in the test on `domain` (100..232): 31000..32320, below both
/// the RTPS ports of the test domains (7400 + 250 * domain >= 32400) and the kernel's ephemeral
/// ports (32768 and up). `k` (0..9) gives a test case more than one.
inline int game_port(int domain, int k = 0) {
  return 30000 + 10 * domain + k;
}

class LoopbackUdp {
 public:
  /// Bound to 127.0.0.1:`port` (0: a port the kernel picks).
  explicit LoopbackUdp(int port = 0) : fd_(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
    if (fd_ < 0) throw std::runtime_error("cannot make a UDP socket");
    sockaddr_in at{};
    at.sin_family = AF_INET;
    at.sin_port = htons(static_cast<std::uint16_t>(port));
    at.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&at), sizeof at) != 0) {
      ::close(fd_);
      throw std::runtime_error("cannot bind 127.0.0.1:" + std::to_string(port));
    }
    socklen_t length = sizeof at;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&at), &length);
    port_ = ntohs(at.sin_port);
  }
  ~LoopbackUdp() { ::close(fd_); }
  LoopbackUdp(const LoopbackUdp&) = delete;
  LoopbackUdp& operator=(const LoopbackUdp&) = delete;

  int port() const { return port_; }
  bool send(int port, const std::vector<std::uint8_t>& bytes) const {
    return send(port, bytes.data(), bytes.size());
  }
  bool send(int port, const std::uint8_t* bytes, std::size_t size) const {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<std::uint16_t>(port));
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return ::sendto(fd_, bytes, size, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) >= 0;
  }
  /// The next datagram within `timeout`; nullopt when none came.
  std::optional<std::vector<std::uint8_t>> receive(std::chrono::milliseconds timeout) const {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return std::nullopt;
    std::vector<std::uint8_t> buffer(2048);
    const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), 0);
    if (n < 0) return std::nullopt;
    buffer.resize(static_cast<std::size_t>(n));
    return buffer;
  }

 private:
  int fd_;
  int port_ = 0;
};

}  // namespace ilm::test
