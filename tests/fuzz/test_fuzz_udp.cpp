// Raw datagrams at the services' RTPS ports: random bytes, and RTPS messages with damaged
// submessages (rtps_datagrams.hpp) from the GUID prefix of the test's participant, which the
// service has discovered, so that they reach past the header checks into its endpoints. Sent with
// a plain UDP socket to 127.0.0.1 only, on ports found in /proc/net/udp (the service's sockets in
// its domain's port range), bounded in count and time. Afterwards the service is alive and still
// reports health and does its job. ilm-gamecontroller's game port (UDP 3838 on a field) has the
// same treatment with random and mangled GameController packets: every datagram is accounted for.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "fuzz_budget.hpp"
#include "ilm/gamecontroller/packets.hpp"
#include "rtps_datagrams.hpp"
#include "service_under_fuzz.hpp"
#include "test_domains.hpp"
#include "test_udp_socket.hpp"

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
  if (target.service == "ilm-gamecontroller")
    argv.insert(argv.end(), {"--team", "7", "--player", "3", "--listen-address", "127.0.0.1", "--port",
                             std::to_string(test::game_port(target.domain))});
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
                                           Target{"ilm-sim", test::domain(3)},
                                           Target{"ilm-gamecontroller", test::domain(5)}),
                         [](const ::testing::TestParamInfo<Target>& param_info) {
                           std::string name = param_info.param.service.substr(4);
                           name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
                           return name;
                         });

// ---- ilm-gamecontroller's game port ----------------------------------------------------------

/// "a=1 b=2" after the "; " of a health detail -> {a: 1, b: 2} (whole numbers only).
std::map<std::string, unsigned long long> detail_counts(const std::string& detail) {
  std::map<std::string, unsigned long long> out;
  std::istringstream in(detail.substr(detail.find(';') + 1));
  std::string item;
  while (in >> item) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || item.find_first_not_of("0123456789", eq + 1) != std::string::npos)
      continue;
    out[item.substr(0, eq)] = std::stoull(item.substr(eq + 1));
  }
  return out;
}

/// A GameController packet at random: either version, our team (7) on either side or absent,
/// every field at random within its range.
gamecontroller::GameControlData random_game(std::mt19937& rng) {
  namespace gc = gamecontroller;
  gc::GameControlData d;
  d.version = fuzz::chance(rng, 0.5) ? 18 : 19;
  d.packet_number = static_cast<std::uint8_t>(rng());
  d.players_per_team = static_cast<std::uint8_t>(fuzz::pick(rng, 21));
  d.state = static_cast<gc::GameState>(fuzz::pick(rng, 5));
  d.phase = static_cast<gc::GamePhase>(fuzz::pick(rng, 4));
  d.set_play = static_cast<gc::SetPlay>(fuzz::pick(rng, 7));
  d.first_half = fuzz::chance(rng, 0.5);
  d.kicking_team = static_cast<std::uint8_t>(rng());
  d.secs_remaining = static_cast<std::int16_t>(rng());
  const std::size_t own = fuzz::pick(rng, 3);  // 2: neither side is ours
  for (std::size_t t = 0; t < 2; ++t) {
    d.teams[t].team_number = t == own ? 7 : static_cast<std::uint8_t>(8 + fuzz::pick(rng, 200));
    d.teams[t].score = static_cast<std::uint8_t>(rng());
    for (auto& p : d.teams[t].players)
      p = {static_cast<gc::Penalty>(fuzz::pick(rng, 12)), static_cast<std::uint8_t>(rng()),
           static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng())};
  }
  return d;
}

TEST(FuzzUdpGamePort, GameControllerCountsEveryDatagramAndKeepsTakingGoodOnes) {
  constexpr int kDomain = test::domain(6);
  const int port = test::game_port(kDomain);
  fuzz::ServiceUnderFuzz s(
      {test::service_binary("ilm-gamecontroller"), "--domain", std::to_string(kDomain), "--team", "7",
       "--player", "3", "--listen-address", "127.0.0.1", "--port", std::to_string(port)},
      kDomain, "ilm-gamecontroller");
  std::mutex mutex;
  std::optional<msg::GameState> state;
  dds::Reader<msg::GameState, msg::GameStatePubSubType> states(
      s.participant(), "game_state", [&](const msg::GameState& g, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        state = g;
      });
  ASSERT_TRUE(test::wait_until([&] { return s.latest().has_value(); }, 15s));
  const fuzz::Counters before = *s.latest();

  fuzz::Budget budget("udp.ilm-gamecontroller.game-port", 6000, 3.0);
  std::mt19937& rng = budget.rng();
  test::LoopbackUdp sender;
  unsigned long long sent = 0, valid = 0;
  while (budget.next()) {
    fuzz::Bytes datagram;
    const std::size_t kind = fuzz::pick(rng, 10);
    if (kind < 3) {
      datagram = fuzz::random_datagram(rng);
      if (datagram.size() > 1400) datagram.resize(1400);
    } else {
      datagram = gamecontroller::encode(random_game(rng));
      if (kind < 8) {
        // Mangled: a few bytes changed, or the datagram cut or lengthened.
        const std::size_t flips = 1 + fuzz::pick(rng, 4);
        for (std::size_t k = 0; k < flips; ++k)
          datagram[fuzz::pick(rng, datagram.size())] = static_cast<std::uint8_t>(rng());
        if (fuzz::chance(rng, 0.3)) datagram.resize(fuzz::pick(rng, 260));
      } else {
        ++valid;
      }
    }
    if (sender.send(port, datagram.data(), datagram.size())) ++sent;
    // A rate, not a wait: at most about 4000 a second (the service reads 256 per 20 ms tick), so the
    // datagrams test its decoding rather than the kernel's socket buffer.
    if (budget.done() % 4 == 0) std::this_thread::sleep_for(1ms);
  }
  budget.report(std::to_string(sent) + " datagrams to the game port " + std::to_string(port) + ", " +
                std::to_string(valid) + " of them valid");
  ASSERT_TRUE(s.child().running()) << "ilm-gamecontroller died";
  const std::optional<fuzz::Counters> after = s.health_after(dds::now_seconds(), 10s);
  ASSERT_TRUE(after) << "ilm-gamecontroller reports no health after the datagrams";
  // Every datagram it read is accounted for once: taken, another game's, or dropped by reason.
  const auto c = detail_counts(after->detail);
  const unsigned long long read = after->received - before.received;
  EXPECT_LE(read, sent);
  EXPECT_GT(read, sent / 2) << "most datagrams on loopback arrive";
  EXPECT_EQ(c.at("taken") + c.at("other_team") + c.at("wrong_header") + c.at("unknown_version") +
                c.at("wrong_length") + c.at("field_out_of_range"),
            after->received)
      << after->detail;
  EXPECT_EQ(after->dropped, c.at("wrong_header") + c.at("unknown_version") + c.at("wrong_length") +
                                c.at("field_out_of_range"));
  EXPECT_GT(c.at("taken"), 0u) << after->detail;

  // Still taking good packets: a FINISHED game for us, first half, is seen.
  gamecontroller::GameControlData last;
  last.state = gamecontroller::GameState::kFinished;
  last.teams[1].team_number = 7;
  last.teams[0].team_number = 99;
  last.secs_remaining = 1234;
  const fuzz::Bytes good = gamecontroller::encode(last);
  EXPECT_TRUE(test::wait_until(
      [&] {
        sender.send(port, good.data(), good.size());
        std::lock_guard<std::mutex> lock(mutex);
        return state && state->state() == msg::GAME_FINISHED && state->opponent_team_number() == 99;
      },
      5s))
      << "no game_state of a good packet after the fuzz: " << s.latest()->detail;
}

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
