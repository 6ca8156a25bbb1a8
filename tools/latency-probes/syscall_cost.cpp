// syscall_cost: what the cheapest system call (getpid, through syscall(2) so that no library caches
// it) and a steady_clock read cost on this machine. Every DDS hop makes a dozen or more system
// calls (recvfrom, sendto, futex wake-ups of Fast DDS's threads), so their price sets the floor
// of the pipeline's latency. Prints one JSON line. Used by tools/latency_probes.sh.
//
//   syscall_cost [--count N]
#include <sys/syscall.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>

int main(int argc, char** argv) {
  CLI::App cli{"Cost of a system call and of a clock read on this machine; prints a JSON line."};
  int count = 200000;
  cli.add_option("--count", count, "calls of each")->check(CLI::Range(1000, 100000000));
  CLI11_PARSE(cli, argc, argv);
  using Clock = std::chrono::steady_clock;
  long sink = 0;
  const Clock::time_point t0 = Clock::now();
  for (int k = 0; k < count; ++k) sink += syscall(SYS_getpid);
  const Clock::time_point t1 = Clock::now();
  for (int k = 0; k < count; ++k) sink += Clock::now().time_since_epoch().count() & 1;
  const Clock::time_point t2 = Clock::now();
  const auto per_call_ns = [count](Clock::duration d) {
    return std::chrono::duration<double, std::nano>(d).count() / count;
  };
  std::cout << nlohmann::json{{"probe", "syscall_cost"},
                              {"getpid_syscall_ns", per_call_ns(t1 - t0)},
                              {"steady_clock_now_ns", per_call_ns(t2 - t1)},
                              {"sink", sink % 2}}
                   .dump()
            << std::endl;
  return 0;
}
