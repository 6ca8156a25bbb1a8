// sleep_lag: how late a thread that sleeps until a deadline wakes up on this machine. ilm-sim
// stamps every sample with its tick, so this lateness would count as latency of everything
// downstream if it slept to the tick (it sleeps to 0.3 ms before and spins the rest: sim_app.cpp).
// Prints one JSON line. Used by tools/latency_probes.sh.
//
//   sleep_lag [--rate HZ] [--count N]
#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "ilm/core/evaluation/run_statistics.hpp"

int main(int argc, char** argv) {
  CLI::App cli{"Lateness of sleep_until on this machine; prints a JSON line."};
  double rate = 100.0;
  int count = 500;
  cli.add_option("--rate", rate, "deadlines per second")->check(CLI::Range(1.0, 10000.0));
  cli.add_option("--count", count, "deadlines")->check(CLI::Range(10, 1000000));
  CLI11_PARSE(cli, argc, argv);
  using Clock = std::chrono::steady_clock;
  std::vector<double> late_s;
  late_s.reserve(static_cast<std::size_t>(count));
  const Clock::time_point start = Clock::now();
  for (int k = 1; k <= count; ++k) {
    const auto deadline =
        start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(k / rate));
    std::this_thread::sleep_until(deadline);
    late_s.push_back(std::chrono::duration<double>(Clock::now() - deadline).count());
  }
  const ilm::PercentileSummary late = ilm::summarize(late_s);
  std::cout << nlohmann::json{{"probe", "sleep_lag"},
                              {"rate_hz", rate},
                              {"late_ms",
                               {{"p50", late.p50 * 1e3}, {"p99", late.p99 * 1e3}, {"max", late.max * 1e3}}}}
                   .dump()
            << std::endl;
  return 0;
}
