// ilm-gamecontroller as a real process: the test plays the GameController on 127.0.0.1 (a port of
// its own, never a broadcast) and reads `game_state` and `health` over loopback DDS on its own
// domain. Version 18 and 19 packets with the robot's team on either side become game_state with
// this robot's penalty; malformed datagrams are counted by reason and the process survives them;
// return packets reach the test's socket about once a second with the fused pose the test
// published, and none before the GameController was heard; silence is reported (game_state and
// health) and keeps the last state; ilm-ctl status shows the state as a late joiner; bad settings
// and a port in use exit non-zero before any DDS traffic, saying why.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "child_process.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/gamecontroller/packets.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "temp_dir.hpp"
#include "test_domains.hpp"
#include "test_udp_socket.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;
namespace gc = gamecontroller;

constexpr int kTeam = 7, kPlayer = 3, kOpponent = 12;

/// "a=1 b=2" after the "; " of a health detail -> {a: 1, b: 2} (numbers only).
std::map<std::string, double> parse_detail(const std::string& detail) {
  std::map<std::string, double> out;
  std::istringstream in(detail.substr(detail.find(';') + 1));
  std::string item;
  while (in >> item)
    if (const auto eq = item.find('='); eq != std::string::npos) {
      try {
        out[item.substr(0, eq)] = std::stod(item.substr(eq + 1));
      } catch (const std::exception&) {
        out[item.substr(0, eq)] = -1;  // "never"
      }
    }
  return out;
}

/// A packet of `version` with our team on side `own_side`: `state`, our player 3's `penalty`.
gc::GameControlData game(std::uint8_t version, int own_side, gc::GameState state,
                         gc::Penalty penalty = gc::Penalty::kNone, std::uint8_t secs = 0) {
  gc::GameControlData d;
  d.version = version;
  d.state = state;
  d.players_per_team = 4;
  d.kicking_team = kTeam;
  d.secs_remaining = 600;
  gc::TeamInfo& own = d.teams[static_cast<std::size_t>(own_side)];
  gc::TeamInfo& other = d.teams[static_cast<std::size_t>(1 - own_side)];
  own.team_number = kTeam;
  own.score = 1;
  own.players[kPlayer - 1] = {penalty, secs, 0, version == 19 ? std::uint8_t{1} : std::uint8_t{0}};
  other.team_number = kOpponent;
  other.players[kPlayer - 1] = {gc::Penalty::kPushing, 30, 0, 0};  // not us: never our penalty
  return d;
}

/// A GameController on the test's socket: sends the current packet at 5 Hz until stopped.
class FakeGameController {
 public:
  explicit FakeGameController(int port) : port_(port) {}
  ~FakeGameController() { silence(); }
  void play(gc::GameControlData d) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      packet_ = d;
    }
    if (!thread_.joinable()) {
      stop_ = false;
      thread_ = std::thread([this] { run(); });
    }
  }
  void silence() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  test::LoopbackUdp& socket() { return socket_; }
  int port() const { return port_; }

 private:
  void run() {
    std::uint8_t number = 0;
    while (!stop_) {
      std::vector<std::uint8_t> bytes;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        packet_.packet_number = number++;
        bytes = gc::encode(packet_);
      }
      socket_.send(port_, bytes);
      std::this_thread::sleep_for(200ms);  // the GameController's rate, not a wait
    }
  }

  int port_;
  test::LoopbackUdp socket_;  // return packets come back to it
  std::mutex mutex_;
  gc::GameControlData packet_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class GameControllerHarness {
 public:
  GameControllerHarness(int domain, const std::vector<std::string>& extra)
      : domain_(domain),
        controller_(test::game_port(domain)),
        participant_(domain, dds::default_profiles_path(), "test_gamecontroller_service"),
        fused_(participant_, "fused_state"),
        states_(
            participant_, "game_state",
            [this](const msg::GameState& s, const dds::fdds::SampleInfo&) {
              std::lock_guard<std::mutex> lock(mutex_);
              last_state_ = s;
              ++states_received_;
            },
            dds::for_robot("robot1")),
        health_(participant_, "health", [this](const msg::Health& h, const dds::fdds::SampleInfo&) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (h.process() == "ilm-gamecontroller") last_health_ = h;
        }) {
    std::vector<std::string> argv = {test::service_binary("ilm-gamecontroller"),
                                     "--domain",
                                     std::to_string(domain),
                                     "--team",
                                     std::to_string(kTeam),
                                     "--player",
                                     std::to_string(kPlayer),
                                     "--listen-address",
                                     "127.0.0.1",
                                     "--port",
                                     std::to_string(controller_.port()),
                                     "--return-port",
                                     std::to_string(controller_.socket().port())};
    argv.insert(argv.end(), extra.begin(), extra.end());
    process_.emplace(argv);
  }

  bool up() {
    return test::wait_until(
        [&] {
          std::lock_guard<std::mutex> lock(mutex_);
          return last_health_.has_value() && last_state_.has_value() && fused_.matched() > 0;
        },
        15s);
  }
  /// Waits until the newest game_state satisfies `condition`.
  template <class Condition>
  bool state_becomes(Condition condition, std::chrono::milliseconds timeout = 4s) {
    return test::wait_until(
        [&] {
          std::lock_guard<std::mutex> lock(mutex_);
          return last_state_ && condition(*last_state_);
        },
        timeout);
  }
  template <class Condition>
  bool health_becomes(Condition condition, std::chrono::milliseconds timeout = 4s) {
    return test::wait_until(
        [&] {
          std::lock_guard<std::mutex> lock(mutex_);
          return last_health_ && condition(*last_health_, parse_detail(last_health_->detail().to_string()));
        },
        timeout);
  }
  msg::GameState state() {
    std::lock_guard<std::mutex> lock(mutex_);
    return *last_state_;
  }
  std::string health_detail() {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_health_ ? last_health_->detail().to_string() : "no health";
  }
  void publish_pose(double x, double y, double theta) {
    msg::FusedState f;
    f.robot_id("robot1");
    f.stamp(dds::to_stamp(dds::now_seconds()));
    f.pose().x(x);
    f.pose().y(y);
    f.pose().theta(theta);
    f.localized(true);
    fused_.write(f);
  }

  int domain_;
  FakeGameController controller_;
  dds::Participant participant_;
  dds::Writer<msg::FusedState, msg::FusedStatePubSubType> fused_;
  std::mutex mutex_;
  std::optional<msg::GameState> last_state_;
  unsigned long long states_received_ = 0;
  std::optional<msg::Health> last_health_;
  dds::Reader<msg::GameState, msg::GameStatePubSubType> states_;
  dds::Reader<msg::Health, msg::HealthPubSubType> health_;
  std::optional<test::ChildProcess> process_;  // last: stopped before the readers go
};

std::string text(const msg::GameState& s) {
  std::ostringstream out;
  out << "heard " << s.heard() << " alive " << s.gamecontroller_alive() << " state " << s.state()
      << " penalty " << s.penalty() << " team_index " << int(s.team_index()) << " version "
      << int(s.version());
  return out.str();
}

TEST(GameControllerService, PacketsOfBothVersionsAndSidesBecomeGameStateAndSilenceIsReported) {
  GameControllerHarness h(test::domain(0), {"--silence-timeout", "1.5"});
  ASSERT_TRUE(h.up()) << "ilm-gamecontroller sent no health or game_state within 15 s";
  // ilm-monitor records the game's timeline in its report (game_states).
  const TempDir dir;
  test::ChildProcess monitor({test::service_binary("ilm-monitor"), "--domain", std::to_string(h.domain_),
                              "--robot-id", "robot1", "--no-live", "--http", "", "--no-mcap", "--out",
                              dir.path("run")});
  // The monitor has no health topic to wait on: an allowance for its start and matching.
  std::this_thread::sleep_for(1500ms);
  EXPECT_FALSE(h.state().heard()) << "nothing sent yet";
  EXPECT_FALSE(h.state().gamecontroller_alive());
  EXPECT_EQ(h.state().team_number(), kTeam);
  EXPECT_EQ(h.state().player_number(), kPlayer);

  // No return packet before the GameController was heard: there is no address to send it to. (An
  // absence: 2.5 s is two and a half return periods.)
  h.publish_pose(1.5, -2.0, 0.3);
  EXPECT_FALSE(h.controller_.socket().receive(2500ms)) << "a return packet before any GameController packet";

  // Version 18, our team first: READY.
  h.controller_.play(game(18, 0, gc::GameState::kReady));
  ASSERT_TRUE(h.state_becomes([](const msg::GameState& s) {
    return s.heard() && s.gamecontroller_alive() && s.state() == msg::GAME_READY;
  })) << text(h.state());
  msg::GameState s = h.state();
  EXPECT_EQ(s.version(), 18);
  EXPECT_EQ(s.team_index(), 0);
  EXPECT_EQ(s.opponent_team_number(), kOpponent);
  EXPECT_EQ(s.own_score(), 1);
  EXPECT_TRUE(s.our_kick_off());
  EXPECT_FALSE(s.penalized()) << "the opponents' player 3 is penalized, not us";
  EXPECT_GE(s.packet_age(), 0.0);
  EXPECT_LT(s.packet_age(), 1.0);
  EXPECT_NEAR(dds::to_seconds(s.stamp()), dds::now_seconds(), 2.0);

  // Version 19, our team second (the sides swapped): PLAYING, and we are penalized.
  h.controller_.play(game(19, 1, gc::GameState::kPlaying, gc::Penalty::kPickUp, 25));
  ASSERT_TRUE(h.state_becomes([](const msg::GameState& st) { return st.penalized(); })) << text(h.state());
  s = h.state();
  EXPECT_EQ(s.version(), 19);
  EXPECT_EQ(s.state(), msg::GAME_PLAYING);
  EXPECT_EQ(s.team_index(), 1);
  EXPECT_EQ(s.penalty(), msg::PENALTY_PICK_UP);
  EXPECT_EQ(s.secs_till_unpenalised(), 25);
  EXPECT_EQ(s.cautions(), 1);
  // Unpenalized.
  h.controller_.play(game(19, 1, gc::GameState::kPlaying));
  ASSERT_TRUE(h.state_becomes([](const msg::GameState& st) { return !st.penalized(); })) << text(h.state());
  EXPECT_EQ(h.state().penalty(), msg::PENALTY_NONE);

  // Return packets: to the GameController's address and the configured port, with the fused pose
  // in mm and rad, about once a second.
  h.publish_pose(1.5, -2.0, 0.3);
  std::optional<gc::ReturnData> returned;
  ASSERT_TRUE(test::wait_until(
      [&] {
        const auto bytes = h.controller_.socket().receive(100ms);
        if (!bytes) return false;
        returned = gc::decode_return(bytes->data(), bytes->size());
        return returned && std::fabs(returned->pose[0] - 1500.0f) < 0.5f;
      },
      4s))
      << "no return packet with the fused pose";
  EXPECT_EQ(returned->team_num, kTeam);
  EXPECT_EQ(returned->player_num, kPlayer);
  EXPECT_EQ(returned->fallen, 0);
  EXPECT_FLOAT_EQ(returned->pose[1], -2000.0f);
  EXPECT_NEAR(returned->pose[2], 0.3f, 1e-6);
  EXPECT_FLOAT_EQ(returned->ball_age, -1.0f);
  int returns = 0;
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < 3500ms)
    if (const auto bytes = h.controller_.socket().receive(100ms);
        bytes && gc::decode_return(bytes->data(), bytes->size()))
      ++returns;
  EXPECT_GE(returns, 2) << "return packets in 3.5 s";
  EXPECT_LE(returns, 5) << "return packets in 3.5 s";

  // ilm-ctl status, a late joiner, shows the game it last saw.
  const auto [code, output] = test::run_capture(
      test::tool_binary("ilm-ctl"), "--domain " + std::to_string(h.domain_) + " --timeout 3 status");
  EXPECT_EQ(code, 0) << output;
  EXPECT_NE(output.find("team 7 player 3: playing"), std::string::npos) << output;
  EXPECT_NE(output.find("not penalized"), std::string::npos) << output;
  EXPECT_NE(output.find("GameController alive"), std::string::npos) << output;

  // Silence: reported within the 1.5 s timeout (plus a tick), in game_state and in health, and the
  // last game kept.
  h.controller_.silence();
  const auto silent_from = std::chrono::steady_clock::now();
  ASSERT_TRUE(h.state_becomes([](const msg::GameState& st) { return !st.gamecontroller_alive(); }))
      << text(h.state());
  EXPECT_LT(std::chrono::steady_clock::now() - silent_from, 3s);
  s = h.state();
  EXPECT_TRUE(s.heard());
  EXPECT_EQ(s.state(), msg::GAME_PLAYING) << "silence is no change of the game";
  EXPECT_GE(s.packet_age(), 1.5);
  EXPECT_TRUE(h.health_becomes([](const msg::Health& health, const std::map<std::string, double>&) {
    return health.state() == msg::HEALTH_DEGRADED &&
           health.detail().to_string().find("GameController silent") != std::string::npos;
  })) << h.health_detail();
  // Periodic samples go on while it is silent, the packet ageing.
  const double age = h.state().packet_age();
  EXPECT_TRUE(h.state_becomes([&](const msg::GameState& st) { return st.packet_age() > age + 0.5; }, 3s));
  // And it comes back.
  h.controller_.play(game(18, 0, gc::GameState::kFinished));
  EXPECT_TRUE(h.state_becomes([](const msg::GameState& st) {
    return st.gamecontroller_alive() && st.state() == msg::GAME_FINISHED;
  })) << text(h.state());

  h.process_->signal(SIGTERM);
  EXPECT_EQ(test::exit_problem(h.process_->wait_for_exit(3s)), "") << "ilm-gamecontroller";

  // The monitor's timeline: every change above, in order, the 1 Hz repeats left out.
  monitor.signal(SIGTERM);
  ASSERT_EQ(test::exit_problem(monitor.wait_for_exit(5s)), "") << "ilm-monitor";
  std::ifstream report_file(dir.path("run") + "/report.json");
  ASSERT_TRUE(report_file) << "no report.json";
  const nlohmann::json timeline = nlohmann::json::parse(report_file)["game_states"];
  std::vector<std::string> seen;
  for (const nlohmann::json& g : timeline)
    seen.push_back(g["state"].get<std::string>() + (g["penalized"].get<bool>() ? " penalized" : "") +
                   (g["gamecontroller_alive"].get<bool>() ? "" : " silent"));
  const std::vector<std::string> expected = {"ready", "playing penalized", "playing", "playing silent",
                                             "finished"};
  EXPECT_EQ(seen, expected) << timeline.dump();
}

TEST(GameControllerService, MalformedDatagramsAreCountedByReasonAndOtherTeamsApart) {
  GameControllerHarness h(test::domain(1), {});
  ASSERT_TRUE(h.up());
  test::LoopbackUdp sender;
  const int port = h.controller_.port();
  std::vector<std::uint8_t> good = gc::encode(game(19, 0, gc::GameState::kSet));
  std::vector<std::uint8_t> header = good, version = good, longer = good, range = good, other_game, empty;
  header[1] = 'X';
  version[4] = 17;
  longer.push_back(0);
  range[10] = 7;  // state
  gc::GameControlData others = game(18, 0, gc::GameState::kPlaying);
  others.teams[0].team_number = 3;  // teams 3 and 12: another game's packet
  other_game = gc::encode(others);
  for (int k = 0; k < 3; ++k) {
    for (const std::vector<std::uint8_t>* bytes : {&header, &version, &longer, &range, &other_game, &empty}) {
      ASSERT_TRUE(sender.send(port, *bytes));
      std::this_thread::sleep_for(5ms);  // a spacing, so the socket's buffer never overflows
    }
  }
  ASSERT_TRUE(h.health_becomes([](const msg::Health&, const std::map<std::string, double>& d) {
    return d.count("other_team") && d.at("other_team") == 3 && d.at("field_out_of_range") == 3;
  })) << h.health_detail();
  auto d = parse_detail(h.health_detail());
  EXPECT_EQ(d["wrong_header"], 3);
  EXPECT_EQ(d["unknown_version"], 3);
  EXPECT_EQ(d["wrong_length"], 6) << "3 one byte too long, 3 empty";
  EXPECT_EQ(d["taken"], 0);
  EXPECT_EQ(d["since_last"], -1) << "never";
  EXPECT_FALSE(h.state().heard()) << "nothing of ours was taken: " << text(h.state());
  EXPECT_TRUE(h.process_->running()) << "ilm-gamecontroller died of a malformed datagram";
  // Still working: a good packet is taken.
  ASSERT_TRUE(sender.send(port, good));
  ASSERT_TRUE(h.state_becomes([](const msg::GameState& s) {
    return s.heard() && s.state() == msg::GAME_SET;
  })) << text(h.state());
  ASSERT_TRUE(h.health_becomes([](const msg::Health& health, const std::map<std::string, double>& dd) {
    return dd.count("taken") && dd.at("taken") == 1 && health.dropped() == 15 && health.received() >= 19;
  })) << h.health_detail();
}

/// Runs ilm-gamecontroller with `args`: (exit code, its output).
std::pair<int, std::string> run_capture(const std::string& args) {
  return test::run_capture(test::service_binary("ilm-gamecontroller"), args);
}

TEST(GameControllerService, BadSettingsAndAPortInUseExitNonZeroSayingWhy) {
  const std::string domain = " --domain " + std::to_string(test::domain(2));
  const std::string port = " --port " + std::to_string(test::game_port(test::domain(2)));
  auto [code, output] = run_capture("--team 0 --player 3" + port + domain);
  EXPECT_NE(code, 0);
  EXPECT_NE(output.find("team_number"), std::string::npos) << output;
  std::tie(code, output) = run_capture("--team 7 --player 21" + port + domain);
  EXPECT_NE(code, 0);
  EXPECT_NE(output.find("player_number"), std::string::npos) << output;
  std::tie(code, output) = run_capture("--team 7 --player 3 --listen-address 127.0.0.300" + port + domain);
  EXPECT_NE(code, 0);
  EXPECT_NE(output.find("127.0.0.300"), std::string::npos) << output;
  std::tie(code, output) = run_capture("--player 3" + port + domain);
  EXPECT_NE(code, 0);
  EXPECT_NE(output.find("--team"), std::string::npos) << output;
  // The port taken by another socket without SO_REUSEADDR: the bind fails and says where.
  test::LoopbackUdp taken(test::game_port(test::domain(2), 1));
  std::tie(code, output) =
      run_capture("--team 7 --player 3 --port " + std::to_string(taken.port()) + domain + " --duration 1");
  EXPECT_NE(code, 0);
  EXPECT_NE(output.find("cannot bind UDP 127.0.0.1:" + std::to_string(taken.port())), std::string::npos)
      << output;
}

}  // namespace
}  // namespace ilm
