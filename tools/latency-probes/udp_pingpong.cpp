// udp_pingpong: one-way time of a plain UDP datagram between two processes on 127.0.0.1 at a
// given rate (half the round trip), and how long the sender's sendto takes: the floor under every
// DDS hop of the pipeline on this machine. A child process echoes; ports are the kernel's choice.
// Prints one JSON line. Used by tools/latency_probes.sh.
//
//   udp_pingpong [--rate HZ] [--count N]
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <array>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "ilm/core/evaluation/run_statistics.hpp"

namespace {

constexpr std::size_t kDatagram = 200;  // about a landmarks frame

/// A UDP socket bound to 127.0.0.1 on a port the kernel picks.
int loopback_socket(sockaddr_in& address) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) throw std::runtime_error("socket() failed");
  address = {};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  if (bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0)
    throw std::runtime_error("cannot bind a UDP socket to 127.0.0.1");
  return fd;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"One-way UDP latency between two processes on loopback; prints a JSON line."};
  double rate = 100.0;
  int count = 1000;
  cli.add_option("--rate", rate, "datagrams per second")->check(CLI::Range(1.0, 10000.0));
  cli.add_option("--count", count, "round trips")->check(CLI::Range(10, 1000000));
  CLI11_PARSE(cli, argc, argv);
  try {
    sockaddr_in ping_address{}, echo_address{};
    const int ping = loopback_socket(ping_address);
    const int echo = loopback_socket(echo_address);
    std::array<char, kDatagram> buffer{};
    const pid_t child = fork();
    if (child == 0) {  // the echo: returns every datagram until an empty one
      for (;;) {
        const ssize_t n = recv(echo, buffer.data(), buffer.size(), 0);
        if (n <= 0) _exit(0);
        sendto(echo, buffer.data(), static_cast<std::size_t>(n), 0,
               reinterpret_cast<sockaddr*>(&ping_address), sizeof ping_address);
      }
    }
    using Clock = std::chrono::steady_clock;
    std::vector<double> one_way_s, send_s;
    const Clock::time_point start = Clock::now();
    for (int k = 1; k <= count; ++k) {
      std::this_thread::sleep_until(
          start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(k / rate)));
      const Clock::time_point t0 = Clock::now();
      sendto(ping, buffer.data(), buffer.size(), 0, reinterpret_cast<sockaddr*>(&echo_address),
             sizeof echo_address);
      const Clock::time_point t1 = Clock::now();
      recv(ping, buffer.data(), buffer.size(), 0);
      send_s.push_back(std::chrono::duration<double>(t1 - t0).count());
      one_way_s.push_back(std::chrono::duration<double>(Clock::now() - t0).count() / 2.0);
    }
    sendto(ping, buffer.data(), 0, 0, reinterpret_cast<sockaddr*>(&echo_address), sizeof echo_address);
    waitpid(child, nullptr, 0);
    const ilm::PercentileSummary one_way = ilm::summarize(one_way_s), send = ilm::summarize(send_s);
    std::cout << nlohmann::json{{"probe", "udp_pingpong"},
                                {"rate_hz", rate},
                                {"one_way_ms", {{"p50", one_way.p50 * 1e3}, {"p99", one_way.p99 * 1e3}}},
                                {"sendto_ms", {{"p50", send.p50 * 1e3}, {"p99", send.p99 * 1e3}}}}
                     .dump()
              << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "udp_pingpong: " << e.what() << '\n';
    return 1;
  }
}
