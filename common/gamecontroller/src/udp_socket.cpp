#include "ilm/gamecontroller/udp_socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace ilm {

std::optional<std::uint32_t> parse_ipv4(const std::string& text) {
  in_addr parsed{};
  if (inet_pton(AF_INET, text.c_str(), &parsed) != 1) return std::nullopt;
  return ntohl(parsed.s_addr);
}

std::string ipv4_to_string(std::uint32_t address) {
  in_addr a{};
  a.s_addr = htonl(address);
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a, text, sizeof text);
  return text;
}

UdpSocket::UdpSocket(const std::string& address, int port) {
  const auto where = [&] { return address + ":" + std::to_string(port); };
  const std::optional<std::uint32_t> ip = parse_ipv4(address);
  if (!ip) throw std::runtime_error("listen address '" + address + "': not an IPv4 address");
  if (port < 0 || port > 65535)
    throw std::runtime_error("listen port " + std::to_string(port) + ": not 0..65535");
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("cannot make a UDP socket: ") + std::strerror(errno));
  const int on = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_port = htons(static_cast<std::uint16_t>(port));
  at.sin_addr.s_addr = htonl(*ip);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&at), sizeof at) != 0) {
    const std::string reason = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error("cannot bind UDP " + where() + ": " + reason);
  }
  socklen_t length = sizeof at;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&at), &length);
  port_ = ntohs(at.sin_port);
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

std::optional<UdpSocket::Datagram> UdpSocket::receive(std::uint8_t* buffer, std::size_t capacity) {
  sockaddr_in from{};
  socklen_t length = sizeof from;
  // MSG_TRUNC: the datagram's real length, so that an oversized one is refused as too long rather
  // than read as a packet cut to the buffer.
  const ssize_t n = ::recvfrom(fd_, buffer, capacity, MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &length);
  if (n < 0) return std::nullopt;  // EAGAIN: none waits (or an error the next call sees again)
  Datagram d;
  d.size = static_cast<std::size_t>(n);
  d.sender = ntohl(from.sin_addr.s_addr);
  d.sender_port = ntohs(from.sin_port);
  return d;
}

bool UdpSocket::send_to(std::uint32_t address, int port, const std::uint8_t* bytes, std::size_t size) {
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  to.sin_addr.s_addr = htonl(address);
  return ::sendto(fd_, bytes, size, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
         static_cast<ssize_t>(size);
}

}  // namespace ilm
