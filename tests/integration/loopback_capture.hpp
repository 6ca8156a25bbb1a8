#pragma once
// Everything that crosses the loopback interface while the object lives, as raw frames (an
// AF_PACKET socket on "lo", like tcpdump -i lo), so that a test can ask whether some bytes ever
// went over the wire in clear (an encrypted pose never does). Needs root (CAP_NET_RAW).

#include <arpa/inet.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace ilm::test {

class LoopbackCapture {
 public:
  /// At most this much is kept (the first bytes of a run); a test's few seconds stay far below.
  static constexpr std::size_t kMaxBytes = 256u << 20;

  LoopbackCapture() {
    fd_ = socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    if (fd_ < 0) throw std::runtime_error("cannot open a packet socket (needs root)");
    sockaddr_ll address{};
    address.sll_family = AF_PACKET;
    address.sll_protocol = htons(ETH_P_ALL);
    address.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    if (address.sll_ifindex == 0 || bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
      close(fd_);
      throw std::runtime_error("cannot bind a packet socket to lo");
    }
    thread_ = std::thread([this] { run(); });
  }
  ~LoopbackCapture() {
    stop_ = true;
    thread_.join();
    close(fd_);
  }
  LoopbackCapture(const LoopbackCapture&) = delete;
  LoopbackCapture& operator=(const LoopbackCapture&) = delete;

  /// Whether `needle` appears in any captured frame.
  bool contains(const std::string& needle) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const std::string& frame : frames_)
      if (std::search(frame.begin(), frame.end(), needle.begin(), needle.end()) != frame.end()) return true;
    return false;
  }
  std::size_t frames() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return frames_.size();
  }

 private:
  void run() {
    std::vector<char> buffer(1 << 16);
    while (!stop_) {
      pollfd waiting{fd_, POLLIN, 0};
      if (poll(&waiting, 1, 50) <= 0) continue;
      const ssize_t n = recv(fd_, buffer.data(), buffer.size(), 0);
      if (n <= 0) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      if (bytes_ + static_cast<std::size_t>(n) > kMaxBytes) continue;
      bytes_ += static_cast<std::size_t>(n);
      frames_.emplace_back(buffer.data(), static_cast<std::size_t>(n));
    }
  }

  int fd_ = -1;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::vector<std::string> frames_;
  std::size_t bytes_ = 0;
  std::thread thread_;
};

/// The bytes of a double as a little-endian CDR payload carries them.
inline std::string bytes_of(double value) {
  std::string bytes(sizeof value, '\0');
  std::memcpy(bytes.data(), &value, sizeof value);
  return bytes;
}

}  // namespace ilm::test
