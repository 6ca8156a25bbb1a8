// Raw datagrams at the services' RTPS ports: random bytes, and RTPS messages with damaged
// submessages (rtps_datagrams.hpp) from the GUID prefix of the test's participant, which the
// service has discovered, so that they reach past the header checks into its endpoints. Sent with
// a plain UDP socket to 127.0.0.1 only, on ports found in /proc/net/udp (the service's sockets in
// its domain's port range), bounded in count and time. Afterwards the service is alive and still
// reports health and does its job.
#include <gtest/gtest.h>

#include <thread>

#include "fuzz_budget.hpp"
#include "rtps_datagrams.hpp"
#include "service_under_fuzz.hpp"
#include "test_domains.hpp"

// As in test_fuzz_handlers.cpp: a mismatch inside Fast DDS 2.9.1 when a DataReader is deleted.
extern "C" const char* __asan_default_options() {
  return "new_delete_type_mismatch=0";
}

namespace ilm {
namespace {

using namespace std::chrono_literals;

struct Target {
  std::string service;
  int domain;
};

/// The service's name in test output, instead of the struct's bytes.
void PrintTo(const Target& target, std::ostream* os) {
  *os << target.service;
}

class FuzzUdp : public ::testing::TestWithParam<Target> {};

TEST_P(FuzzUdp, ServiceSurvivesRawDatagramsAndKeepsWorking) {
  const Target& target = GetParam();
  std::vector<std::string> argv = {test::service_binary(target.service), "--domain",
                                   std::to_string(target.domain)};
  if (target.service == "ilm-fusion") argv.insert(argv.end(), {"--state-file", ""});
  fuzz::ServiceUnderFuzz s(argv, target.domain, target.service);
  ASSERT_TRUE(test::wait_until([&] { return s.latest().has_value(); }, 15s))
      << target.service << " sent no health within 15 s";
  // RTPS ports of the domain (DDSI-RTPS 9.6.1.1: PB 7400 + DG 250 * domain, 250 ports a domain).
  const int base = 7400 + 250 * target.domain;
  const std::set<int> ports = fuzz::others_udp_ports(base, std::min(base + 249, 65535));
  const fuzz::Counters before = *s.latest();
  ASSERT_FALSE(ports.empty()) << "no socket of " << target.service << " in ports " << base << "-"
                              << base + 249;
  std::array<std::uint8_t, 12> prefix{};
  const auto& guid_prefix = s.participant().get()->guid().guidPrefix;
  std::copy(std::begin(guid_prefix.value), std::end(guid_prefix.value), prefix.begin());

  fuzz::Budget budget("udp." + target.service, 6000, 3.0);
  fuzz::LoopbackSender sender;
  const std::vector<int> port_list(ports.begin(), ports.end());
  unsigned long long sent = 0, failed = 0, bytes = 0, rtps = 0;
  while (budget.next()) {
    const bool is_rtps = fuzz::chance(budget.rng(), 0.8);
    const fuzz::Bytes datagram =
        is_rtps ? fuzz::rtps_message(budget.rng(), prefix) : fuzz::random_datagram(budget.rng());
    if (sender.send(fuzz::pick_from(budget.rng(), port_list), datagram)) {
      ++sent;
      bytes += datagram.size();
      rtps += is_rtps ? 1 : 0;
    } else {
      ++failed;  // a full socket buffer: the next ones go on
    }
    // A breath now and then: the point is malformed input, not a flood that only fills buffers.
    if (budget.done() % 64 == 0) std::this_thread::sleep_for(1ms);  // a rate, not a wait
  }
  std::string ports_text;
  for (int port : ports) ports_text += " " + std::to_string(port);
  budget.report(std::to_string(sent) + " datagrams (" + std::to_string(rtps) + " RTPS, " +
                std::to_string(bytes) + " bytes) to ports" + ports_text + ", " + std::to_string(failed) +
                " not sent");
  EXPECT_GT(sent, budget.done() / 2);

  ASSERT_TRUE(s.child().running()) << target.service << " died";
  const std::optional<fuzz::Counters> after = s.health_after(dds::now_seconds(), 10s);
  ASSERT_TRUE(after) << target.service << " reports no health after the datagrams";
  EXPECT_TRUE(s.child().running());
  // The simulator publishes on its own: it still does.
  if (target.service == "ilm-sim") {
    EXPECT_GT(after->published, before.published);
  }
}

INSTANTIATE_TEST_SUITE_P(Services, FuzzUdp,
                         ::testing::Values(Target{"ilm-solver", test::domain(0)},
                                           Target{"ilm-perception", test::domain(1)},
                                           Target{"ilm-fusion", test::domain(2)},
                                           Target{"ilm-sim", test::domain(3)}),
                         [](const ::testing::TestParamInfo<Target>& param_info) {
                           std::string name = param_info.param.service.substr(4);
                           return name;
                         });

/// What the fuzz found (enable when fixed): one RTPS datagram with a Fast DDS statistics
/// submessage (id 0x80, vendor eProsima) whose length is not the rest of the datagram trips an
/// assertion in libfastrtps 2.9.1 (RTPSStatisticsMessages.hpp:128) and aborts the service. In the
/// robot-and-laptop deployment the ports are on the network.
TEST(FuzzUdpFound, DISABLED_OneStatisticsSubmessageKillsAService) {
  constexpr int kDomain = test::domain(4);
  fuzz::ServiceUnderFuzz s({test::service_binary("ilm-solver"), "--domain", std::to_string(kDomain)}, kDomain,
                           "ilm-solver");
  ASSERT_TRUE(test::wait_until([&] { return s.latest().has_value(); }, 15s));
  const int base = 7400 + 250 * kDomain;
  const std::set<int> ports = fuzz::others_udp_ports(base, std::min(base + 249, 65535));
  ASSERT_FALSE(ports.empty());
  fuzz::LoopbackSender sender;
  const auto& prefix = s.participant().get()->guid().guidPrefix;
  for (std::uint8_t length = 4; length <= 64; length = static_cast<std::uint8_t>(length + 4)) {
    fuzz::Bytes datagram = {'R', 'T', 'P', 'S', 2, 3, 0x01, 0x0f};
    datagram.insert(datagram.end(), std::begin(prefix.value), std::end(prefix.value));
    // The statistics submessage, then a PAD: it is not the last one.
    datagram.insert(datagram.end(), {0x80, 0x01, length, 0x00});
    datagram.insert(datagram.end(), length, 0);
    datagram.insert(datagram.end(), {0x01, 0x01, 0x00, 0x00});
    for (int port : ports) sender.send(port, datagram);
  }
  // The datagrams handled, then alive: an absence (no crash), which no condition can wait for.
  std::this_thread::sleep_for(500ms);
  EXPECT_TRUE(s.child().running()) << "ilm-solver died of one datagram";
}

}  // namespace
}  // namespace ilm
