#pragma once
// Datagrams for the services' RTPS ports: random bytes, and RTPS messages with a valid header
// ("RTPS", version 2.x, a vendor id, a GUID prefix) and damaged submessages (real kinds, random
// flags, lengths that lie, entity ids of the builtin endpoints, extreme sequence numbers, parameter
// lists with random ids). Never a locator: submessages and parameters that carry addresses
// (INFO_REPLY, INFO_REPLY_IP4, the *_LOCATOR and *_IPADDRESS parameters) are left out, so that no
// datagram can point a service at an address off this machine.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "mutate.hpp"

namespace ilm::fuzz {

using Bytes = std::vector<std::uint8_t>;

inline void put(Bytes& out, std::uint32_t value, std::size_t size = 4) {
  for (std::size_t k = 0; k < size; ++k) out.push_back(static_cast<std::uint8_t>(value >> (8 * k)));  // LE
}

inline void put_random(std::mt19937& rng, Bytes& out, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) out.push_back(static_cast<std::uint8_t>(rng()));
}

/// Parameter ids that carry a locator or an address (DDSI-RTPS 2.3 table 9.12 and Fast DDS's own).
inline bool carries_address(std::uint16_t pid) {
  static const std::set<std::uint16_t> ids = {0x000b, 0x000c, 0x000e, 0x002f, 0x0030, 0x0031, 0x0032, 0x0033,
                                              0x0034, 0x0045, 0x0046, 0x0047, 0x0048, 0x8000, 0x8001};
  return ids.count(pid) > 0;
}

inline std::uint32_t extreme_u32(std::mt19937& rng) {
  static const std::vector<std::uint32_t> values = {0,          1,          2,          0x7fffffff,
                                                    0x80000000, 0xffffffff, 0xfffffffe, 4096};
  return chance(rng, 0.5) ? pick_from(rng, values) : static_cast<std::uint32_t>(rng());
}

/// A parameter list (PL_CDR_LE) of random parameters, none an address, usually ending in PID_SENTINEL.
inline void put_parameter_list(std::mt19937& rng, Bytes& out) {
  static const std::vector<std::uint16_t> known = {0x0005, 0x0007, 0x0015, 0x0016, 0x001a,
                                                   0x001d, 0x0023, 0x0050, 0x0052, 0x0058,
                                                   0x0059, 0x005a, 0x0062, 0x0070, 0x0071};
  for (std::size_t k = 0, n = pick(rng, 8); k < n; ++k) {
    std::uint16_t pid = chance(rng, 0.7) ? pick_from(rng, known) : static_cast<std::uint16_t>(rng());
    if (carries_address(static_cast<std::uint16_t>(pid & 0x3fff)) || carries_address(pid)) pid = 0x0070;
    const std::size_t length = chance(rng, 0.8) ? 4 * pick(rng, 16) : pick(rng, 0x10000);
    put(out, pid, 2);
    put(out, static_cast<std::uint32_t>(length), 2);
    put_random(rng, out, std::min<std::size_t>(length, chance(rng, 0.8) ? length : pick(rng, 64)));
  }
  if (chance(rng, 0.8)) put(out, 0x00000001);  // PID_SENTINEL, length 0
}

inline void mutate_prefix(std::mt19937& rng, Bytes& prefix) {
  prefix[pick(rng, prefix.size())] ^= static_cast<std::uint8_t>(1u << pick(rng, 8));
}

/// One submessage of a real kind with a body that is partly right and partly random.
inline void put_submessage(std::mt19937& rng, Bytes& out, const std::array<std::uint8_t, 12>& prefix) {
  // PAD, ACKNACK, HEARTBEAT, GAP, INFO_TS, INFO_SRC, INFO_DST, NACK_FRAG, HEARTBEAT_FRAG, DATA,
  // DATA_FRAG, vendor-specific, unknown. Not INFO_REPLY (0x0f) nor INFO_REPLY_IP4 (0x0d).
  // Not 0x80 either: see without_statistics_submessages().
  static const std::vector<std::uint8_t> kinds = {0x01, 0x06, 0x07, 0x08, 0x09, 0x0c, 0x0e,
                                                  0x12, 0x13, 0x15, 0x16, 0x81, 0x42};
  // Builtin endpoints: SPDP, SEDP publications and subscriptions, participant messages; and user ones.
  static const std::vector<std::uint32_t> entities = {
      0xc2000100, 0xc7000100, 0xc2030000, 0xc7030000, 0xc2040000, 0xc7040000, 0xc2000200,
      0xc7000200, 0x02010000, 0x03010000, 0x04010000, 0x07010000, 0};
  const std::uint8_t kind = pick_from(rng, kinds);
  Bytes body;
  switch (kind) {
    case 0x15:    // DATA: extraFlags, octetsToInlineQos, readerId, writerId, writerSN, payload
    case 0x16: {  // DATA_FRAG: the same start, then fragment numbers and sizes
      put(body, 0, 2);
      put(body, chance(rng, 0.8) ? 16 : extreme_u32(rng) & 0xffff, 2);
      put(body, pick_from(rng, entities));
      put(body, pick_from(rng, entities));
      put(body, extreme_u32(rng));  // writerSN high
      put(body, extreme_u32(rng));  // writerSN low
      if (kind == 0x16) {
        put(body, extreme_u32(rng));              // fragmentStartingNum
        put(body, extreme_u32(rng) & 0xffff, 2);  // fragmentsInSubmessage
        put(body, extreme_u32(rng) & 0xffff, 2);  // fragmentSize
        put(body, extreme_u32(rng));              // sampleSize
      }
      static const std::vector<std::uint32_t> encapsulations = {0x00000100, 0x00000300, 0x00000000,
                                                                0x00000200};
      put(body, chance(rng, 0.9) ? pick_from(rng, encapsulations) : static_cast<std::uint32_t>(rng()));
      if (chance(rng, 0.5))
        put_parameter_list(rng, body);
      else
        put_random(rng, body, pick(rng, 300));
      break;
    }
    case 0x06:  // ACKNACK: readerId, writerId, a sequence number set, count
    case 0x07:  // HEARTBEAT: readerId, writerId, firstSN, lastSN, count
    case 0x08:  // GAP
    case 0x12:
    case 0x13:
      put(body, pick_from(rng, entities));
      put(body, pick_from(rng, entities));
      for (std::size_t k = 0, n = 2 + pick(rng, 8); k < n; ++k) put(body, extreme_u32(rng));
      break;
    case 0x09:  // INFO_TS: a timestamp at the edges
      put(body, extreme_u32(rng));
      put(body, extreme_u32(rng));
      break;
    case 0x0c:    // INFO_SRC: unused, version, vendor, prefix
    case 0x0e: {  // INFO_DST: a prefix
      if (kind == 0x0c) put_random(rng, body, 8);
      Bytes p(prefix.begin(), prefix.end());
      if (chance(rng, 0.5)) mutate_prefix(rng, p);
      body.insert(body.end(), p.begin(), p.end());
      break;
    }
    default:
      put_random(rng, body, pick(rng, 64));
  }
  if (chance(rng, 0.3) && !body.empty()) body.resize(pick(rng, body.size()));  // cut short
  std::uint8_t flags = static_cast<std::uint8_t>(rng());
  if (chance(rng, 0.8)) flags |= 0x01;  // little endian, as the body is written
  out.push_back(kind);
  out.push_back(flags);
  // octetsToNextHeader: right, or a lie (0 means "to the end" for the last submessage).
  const std::uint32_t length =
      chance(rng, 0.7) ? static_cast<std::uint32_t>(body.size()) : extreme_u32(rng) & 0xffff;
  put(out, length, 2);
  out.insert(out.end(), body.begin(), body.end());
}

/// Fast DDS 2.9.1 (Debian's build, asserts on) aborts the process on a vendor-specific submessage
/// 0x80 (its statistics submessage) from an eProsima vendor id whose length is not the rest of the
/// datagram: one datagram kills a service (DISABLED_OneStatisticsSubmessageKillsAService in
/// test_fuzz_udp.cpp). Until the library is fixed, such submessages are renumbered 0x81, walking
/// the chain as the receiver does.
inline void without_statistics_submessages(Bytes& message) {
  std::size_t at = 20;  // after the header
  while (at + 4 <= message.size()) {
    if (message[at] == 0x80) message[at] = 0x81;
    const bool little = (message[at + 1] & 0x01) != 0;
    const std::size_t length =
        little ? message[at + 2] | (message[at + 3] << 8) : (message[at + 2] << 8) | message[at + 3];
    if (length == 0) break;  // the last one: to the end of the datagram
    at += 4 + length;
  }
}

/// An RTPS message: a header from `prefix` (the GUID prefix of a participant the service knows, or
/// a damaged or random one) and 1-5 submessages.
inline Bytes rtps_message(std::mt19937& rng, const std::array<std::uint8_t, 12>& prefix) {
  Bytes out = {'R', 'T', 'P', 'S'};
  out.push_back(chance(rng, 0.9) ? 2 : static_cast<std::uint8_t>(rng()));                // major
  out.push_back(chance(rng, 0.9) ? static_cast<std::uint8_t>(1 + pick(rng, 4)) : 0xff);  // minor
  out.push_back(0x01);                                                                   // vendor: eProsima
  out.push_back(chance(rng, 0.9) ? 0x0f : static_cast<std::uint8_t>(rng()));
  Bytes p(prefix.begin(), prefix.end());
  if (chance(rng, 0.3)) mutate_prefix(rng, p);
  if (chance(rng, 0.2)) {
    p.clear();
    put_random(rng, p, 12);
  }
  out.insert(out.end(), p.begin(), p.end());
  for (std::size_t k = 0, n = 1 + pick(rng, 5); k < n; ++k) put_submessage(rng, out, prefix);
  if (chance(rng, 0.2)) {  // byte damage anywhere after the protocol id
    for (std::size_t k = 0, n = 1 + pick(rng, 4); k < n && out.size() > 4; ++k)
      out[4 + pick(rng, out.size() - 4)] ^= static_cast<std::uint8_t>(1u << pick(rng, 8));
  }
  without_statistics_submessages(out);
  return out;
}

/// Random bytes, never starting with the RTPS protocol id (a message that could name a locator).
inline Bytes random_datagram(std::mt19937& rng) {
  Bytes out;
  put_random(rng, out, chance(rng, 0.05) ? pick(rng, 65000) : pick(rng, 1500));
  if (out.size() >= 4 && std::memcmp(out.data(), "RTPS", 4) == 0) out[0] = 'X';
  return out;
}

/// Inodes of this process's sockets (its links "socket:[N]" in /proc/self/fd).
inline std::set<unsigned long> own_socket_inodes() {
  std::set<unsigned long> inodes;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) {
    std::error_code ec;
    const std::string target = std::filesystem::read_symlink(entry.path(), ec).string();
    if (!ec && target.rfind("socket:[", 0) == 0) inodes.insert(std::stoul(target.substr(8)));
  }
  return inodes;
}

/// UDP ports in [lo, hi] bound on 127.0.0.1 or any address by sockets of other processes: on a
/// domain of its own, the service's RTPS ports.
inline std::set<int> others_udp_ports(int lo, int hi) {
  const std::set<unsigned long> own = own_socket_inodes();
  std::set<int> ports;
  std::ifstream in("/proc/net/udp");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string slot, local, remote, state, queues, timer, retransmits;
    unsigned long uid = 0, timeout = 0, inode = 0;
    fields >> slot >> local >> remote >> state >> queues >> timer >> retransmits >> uid >> timeout >> inode;
    const std::size_t colon = local.find(':');
    if (!fields || colon == std::string::npos || own.count(inode) > 0) continue;
    const unsigned long address = std::stoul(local.substr(0, colon), nullptr, 16);
    const int port = static_cast<int>(std::stoul(local.substr(colon + 1), nullptr, 16));
    // /proc shows the address as the bytes in memory read as a number: 0100007F is 127.0.0.1.
    if ((address == 0x0100007FUL || address == 0) && port >= lo && port <= hi) ports.insert(port);
  }
  return ports;
}

/// A plain UDP socket that sends only to 127.0.0.1.
class LoopbackSender {
 public:
  LoopbackSender() : fd_(socket(AF_INET, SOCK_DGRAM, 0)) {
    int size = 1 << 20;
    setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &size, sizeof size);
  }
  ~LoopbackSender() { close(fd_); }
  LoopbackSender(const LoopbackSender&) = delete;
  LoopbackSender& operator=(const LoopbackSender&) = delete;

  bool send(int port, const Bytes& datagram) const {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<std::uint16_t>(port));
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return sendto(fd_, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(&to),
                  sizeof to) >= 0;
  }

 private:
  int fd_;
};

}  // namespace ilm::fuzz
