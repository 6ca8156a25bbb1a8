// The monitor's live view in a real browser: the simulated pipeline of config/deploy/sim_failover.yaml
// (both solvers) as real processes, the monitor serving its page on a port of this test's own, and headless
// Chromium (Debian's chromium, driven by puppeteer-core: tools/web-check/check_live_view.mjs)
// opening it. The page must draw the field of the field file, keep up with the monitor's pushes
// (at least 10 states a second drawn), load nothing from anywhere but the monitor, and show the
// values the pipeline published: the fused pose of a fused_state this test saw on DDS with the
// same stamp, the truth beside it, and the frame's detections joined to landmarks of their type.
// Foxglove's own client library (@foxglove/ws-protocol: tools/web-check/check_foxglove.mjs)
// connects to the monitor's Foxglove WebSocket server and must receive every channel under
// Foxglove's schemas, at the push rate, with the same values. The primary solver is killed and the
// page must show the solver change. Then the recording of the run is replayed in the page and
// driven through its play, pause and slider. A screenshot of each step stays in
// <build>/tests/web_view_screenshots/.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "pipeline_processes.hpp"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;

constexpr int kDomain = test::domain(0);
// TCP, beside the UDP ports 30000 + 10 * domain that the UDP tests take.
constexpr int kHttpPort = 30000 + 10 * kDomain + 5;
constexpr int kFoxglovePort = kHttpPort + 1;
constexpr int kReplayPort = kHttpPort + 2;

/// Runs `command` (stdout into `out`); its exit status and standard error.
std::pair<int, std::string> run_client(const std::string& command, const std::string& out,
                                       const std::string& err) {
  const int status = std::system((command + " > " + out + " 2> " + err).c_str());
  std::ifstream err_file(err);
  return {status, std::string((std::istreambuf_iterator<char>(err_file)), std::istreambuf_iterator<char>())};
}

/// Of the fused_states the test read with `stamp_ns` (within 1 us: a JSON double's rounding), the
/// one whose x is nearest `x`: fusion may publish two states of one stamp (an estimate applied
/// at the newest odometry's time), and a view shows one of them.
std::optional<msg::FusedState> fused_at(std::mutex& mutex,
                                        const std::map<long long, std::vector<msg::FusedState>>& by_stamp,
                                        long long stamp_ns, double x) {
  std::lock_guard<std::mutex> lock(mutex);
  const auto it = by_stamp.lower_bound(stamp_ns - 1000);
  if (it == by_stamp.end() || std::abs(it->first - stamp_ns) >= 1000) return std::nullopt;
  const msg::FusedState* best = nullptr;
  for (const msg::FusedState& s : it->second)
    if (!best || std::abs(s.pose().x() - x) < std::abs(best->pose().x() - x)) best = &s;
  return *best;
}

TEST(WebView, ChromiumAndFoxglovesClientShowThePipelinesFusedPoseTruthAndMatchesLive) {
  const TempDir dir;
  std::mutex mutex;
  std::map<long long, std::vector<msg::FusedState>> fused_by_stamp;  // [ns]
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_web_view");
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused(
      participant, "fused_state",
      [&](const msg::FusedState& s, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        fused_by_stamp[static_cast<long long>(s.stamp().sec()) * 1000000000LL + s.stamp().nanosec()]
            .push_back(s);
      },
      dds::keeping(test::kEveryFusedState));
  // Screenshots of each step, kept in the test's output folder (the build's tests/ folder).
  const std::string shots = (std::filesystem::current_path() / "web_view_screenshots").string();
  std::filesystem::create_directories(shots);
  // The pipeline with both solvers (config/deploy/sim_failover.yaml), so that a killed solver
  // shows as a solver change.
  std::map<std::string, std::unique_ptr<test::ChildProcess>> processes;
  for (auto [name, argv] : test::pipeline_commands("sim_failover", kDomain, dir.path("run"), "")) {
    if (name == "ilm-monitor") {  // a port of its own for each server, instead of none
      argv.erase(
          std::remove_if(argv.begin(), argv.end(),
                         [](const std::string& a) { return a == "--no-http" || a == "--no-foxglove"; }),
          argv.end());
      argv.insert(argv.end(), {"--http", "127.0.0.1:" + std::to_string(kHttpPort), "--foxglove",
                               "127.0.0.1:" + std::to_string(kFoxglovePort)});
    }
    processes[name] = std::make_unique<test::ChildProcess>(argv);
  }
  std::this_thread::sleep_for(12s);  // start-up, 2 s on the touch line, localized and walking

  const std::string url = "http://127.0.0.1:" + std::to_string(kHttpPort) + "/";
  const std::string clients = std::string(ILM_SOURCE_DIR) + "/tools/web-check/";
  const std::string out = dir.path("seen.json"), foxglove_out = dir.path("foxglove.json");
  const auto [status, err_text] = run_client(
      "node " + clients + "check_live_view.mjs " + url + " --seconds 4 --screenshot " + shots + "/live.png",
      out, dir.path("seen.err"));
  const auto [foxglove_status, foxglove_err] =
      run_client("node " + clients + "check_foxglove.mjs ws://127.0.0.1:" + std::to_string(kFoxglovePort) +
                     " --seconds 3",
                 foxglove_out, dir.path("foxglove.err"));
  // The primary solver killed: the backup (ilm-amcl) takes over, and the page says so.
  processes.at("ilm-solver")->signal(SIGKILL);
  std::this_thread::sleep_for(4s);
  const auto [swap_status, swap_err] =
      run_client("node " + clients + "check_live_view.mjs " + url + " --seconds 1 --screenshot " + shots +
                     "/solver-change.png",
                 dir.path("swap.json"), dir.path("swap.err"));
  for (auto& [name, p] : processes)
    if (name != "ilm-solver") {
      EXPECT_TRUE(p->running()) << name << " died";
    }
  processes.clear();
  ASSERT_EQ(swap_status, 0) << "check_live_view.mjs after the kill: " << swap_err;
  std::ifstream swap_file(dir.path("swap.json"));
  const nlohmann::json swapped = nlohmann::json::parse(swap_file);
  EXPECT_EQ(swapped["state"]["robots"][0]["solver"], "amcl") << swapped["state"]["robots"][0].dump();
  std::string events;
  for (const auto& e : swapped["events_text"]) events += e.get<std::string>() + "\n";
  EXPECT_NE(events.find("solver ilm -> amcl"), std::string::npos) << events;
  EXPECT_NE(swapped["robots_text"][0].get<std::string>().find("(amcl)"), std::string::npos);
  bool solver_silent = false;
  for (const auto& row : swapped["processes_text"])
    solver_silent |= row.get<std::string>().rfind("ilm-solversilent", 0) == 0;
  EXPECT_TRUE(solver_silent) << "the killed solver is not shown silent: " << swapped["processes_text"].dump();
  std::printf("screenshots in %s\n", shots.c_str());
  ASSERT_EQ(status, 0) << "check_live_view.mjs: " << err_text;
  ASSERT_EQ(foxglove_status, 0) << "check_foxglove.mjs: " << foxglove_err;
  std::ifstream seen_file(out);
  const nlohmann::json seen = nlohmann::json::parse(seen_file);

  // The field of the field file, and nothing from anywhere but the monitor (no CDN at a venue).
  EXPECT_EQ(seen["landmarks"].get<std::size_t>(),
            FieldMap::from_dimensions(FieldDimensions::adult_size()).landmarks().size());
  EXPECT_EQ(seen["field"]["field_length"].get<double>(), 14.0);
  for (const auto& request : seen["requests"])
    EXPECT_EQ(request.get<std::string>().rfind(url, 0), 0u) << "the page loaded " << request;
  EXPECT_TRUE(seen["errors"].empty()) << seen["errors"].dump();
  // It keeps up: 20 pushes a second, each drawn (a page that fell behind would draw fewer).
  std::printf("states %.1f/s, draws %.1f/s, trail %d points, %d fused-pose pixels\n",
              seen["states_per_second"].get<double>(), seen["draws_per_second"].get<double>(),
              seen["trail_points"].get<int>(), seen["fused_pixels"].get<int>());
  EXPECT_GE(seen["states_per_second"].get<double>(), 10.0);
  EXPECT_GE(seen["draws_per_second"].get<double>(), 10.0);
  EXPECT_GT(seen["fused_pixels"].get<int>(), 20) << "no fused pose drawn";

  // The values the pipeline published: the page's pose is that of the fused_state of its stamp.
  const nlohmann::json& robot = seen["state"]["robots"][0];
  ASSERT_TRUE(robot["localized"].get<bool>()) << robot.dump();
  const long long stamp_ns = std::llround(robot["stamp"].get<double>() * 1e9);
  const std::optional<msg::FusedState> page_state =
      fused_at(mutex, fused_by_stamp, stamp_ns, robot["pose"]["x"].get<double>());
  ASSERT_TRUE(page_state) << "no fused_state with the page's stamp " << stamp_ns;
  const msg::FusedState& published = *page_state;
  const Pose2 pose = dds::from_msg(published.pose());
  EXPECT_NEAR(robot["pose"]["x"].get<double>(), pose.x, 1e-9);
  EXPECT_NEAR(robot["pose"]["y"].get<double>(), pose.y, 1e-9);
  EXPECT_NEAR(robot["pose"]["theta"].get<double>(), pose.theta, 1e-9);
  EXPECT_NEAR(robot["covariance"][0].get<double>(), published.covariance()[0], 1e-12);
  ASSERT_TRUE(robot["truth"].is_object()) << "no truth beside the fused pose in simulation";
  EXPECT_LT(robot["error"]["position"].get<double>(), 0.5);
  EXPECT_EQ(robot["solver"], "ilm");
  // The frame's detections, placed by its estimate, each joined to a landmark of its own type.
  const FieldMap map = FieldMap::from_dimensions(FieldDimensions::adult_size());
  int matched = 0;
  for (const auto& d : robot["frame"]["detections"]) {
    if (!d.contains("matched")) continue;
    ++matched;
    const Eigen::Vector2d at(d["matched"]["x"].get<double>(), d["matched"]["y"].get<double>());
    bool landmark_of_its_type = false;
    for (const Landmark& l : map.landmarks())
      landmark_of_its_type |= (l.p_world - at).norm() < 1e-9 && std::string(to_string(l.type)) == d["type"];
    EXPECT_TRUE(landmark_of_its_type) << d.dump();
    EXPECT_LT((Eigen::Vector2d(d["x"].get<double>(), d["y"].get<double>()) - at).norm(), 1.5) << d.dump();
  }
  EXPECT_GE(matched, 2) << robot["frame"].dump();
  // The text a person reads.
  ASSERT_EQ(seen["robots_text"].size(), 1u);
  EXPECT_NE(seen["robots_text"][0].get<std::string>().find("robot1: localized (ilm)"), std::string::npos)
      << seen["robots_text"][0];
  EXPECT_GE(seen["processes_text"].size(), 4u);  // fusion, perception, sim, solver

  // Foxglove's own client (@foxglove/ws-protocol): the server's info, every channel under its
  // schema, the messages at the push rate, and the values the pipeline published.
  std::ifstream foxglove_file(foxglove_out);
  const nlohmann::json fox = nlohmann::json::parse(foxglove_file);
  EXPECT_EQ(fox["serverInfo"]["name"], "ilm-monitor robot1");
  std::map<std::string, std::string> schemas;
  for (const auto& c : fox["channels"]) {
    EXPECT_EQ(c["encoding"], "json") << c.dump();
    EXPECT_EQ(c["schemaEncoding"], "jsonschema") << c.dump();
    EXPECT_FALSE(nlohmann::json::parse(c["schema"].get<std::string>()).is_discarded());
    schemas[c["topic"]] = c["schemaName"];
  }
  const std::map<std::string, std::string> expected{
      {"/ilm/pose", "foxglove.PoseInFrame"},     {"/ilm/truth", "foxglove.PoseInFrame"},
      {"/ilm/odometry", "foxglove.PoseInFrame"}, {"/ilm/detections", "foxglove.SceneUpdate"},
      {"/ilm/field", "foxglove.SceneUpdate"},    {"/ilm/state", "ilm.LiveState"}};
  EXPECT_EQ(schemas, expected);
  const nlohmann::json& topics = fox["topics"];
  for (const char* topic : {"/ilm/pose", "/ilm/truth", "/ilm/odometry", "/ilm/detections", "/ilm/state"}) {
    ASSERT_TRUE(topics.contains(topic)) << "nothing on " << topic;
    EXPECT_GE(topics[topic]["count"].get<int>(), 30) << topic << ": fewer than 10 a second over 3 s";
    std::printf("Foxglove %s: %d messages in 3 s\n", topic, topics[topic]["count"].get<int>());
  }
  ASSERT_TRUE(topics.contains("/ilm/field"));
  EXPECT_EQ(topics["/ilm/field"]["count"].get<int>(), 1) << "the field once per subscription";
  EXPECT_EQ(topics["/ilm/field"]["last"]["entities"][0]["spheres"].size(), map.landmarks().size());
  const nlohmann::json& fox_pose = topics["/ilm/pose"]["last"];
  const long long fox_stamp = fox_pose["timestamp"]["sec"].get<long long>() * 1000000000LL +
                              fox_pose["timestamp"]["nsec"].get<long long>();
  const std::optional<msg::FusedState> fox_state =
      fused_at(mutex, fused_by_stamp, fox_stamp, fox_pose["pose"]["position"]["x"].get<double>());
  ASSERT_TRUE(fox_state) << "no fused_state with the Foxglove pose's stamp " << fox_stamp;
  const Pose2 fox_published = dds::from_msg(fox_state->pose());
  EXPECT_EQ(fox_pose["frame_id"], "field");
  EXPECT_NEAR(fox_pose["pose"]["position"]["x"].get<double>(), fox_published.x, 1e-9);
  EXPECT_NEAR(fox_pose["pose"]["position"]["y"].get<double>(), fox_published.y, 1e-9);
  const double yaw = 2.0 * std::atan2(fox_pose["pose"]["orientation"]["z"].get<double>(),
                                      fox_pose["pose"]["orientation"]["w"].get<double>());
  EXPECT_NEAR(std::remainder(yaw - fox_published.theta, 2.0 * M_PI), 0.0, 1e-9);
  const nlohmann::json& fox_truth = topics["/ilm/truth"]["last"]["pose"]["position"];
  EXPECT_LT(std::hypot(fox_truth["x"].get<double>() - fox_published.x,
                       fox_truth["y"].get<double>() - fox_published.y),
            1.0);
  // Malformed requests are answered, each with a status message, and the connection goes on (the
  // messages above arrived after them).
  std::string statuses;
  for (const auto& st : fox["status"]) statuses += st["message"].get<std::string>() + "; ";
  EXPECT_NE(statuses.find("no channel 999999"), std::string::npos) << statuses;
  EXPECT_NE(statuses.find("not a JSON object"), std::string::npos) << statuses;
  EXPECT_NE(statuses.find("already in use"), std::string::npos) << statuses;

  // The same run again from its recording: `ilm-monitor --replay RUN_DIR`, driven through the
  // page's own controls (tools/web-check/check_replay.mjs): pause stops the time, the slider
  // puts the view where the run was at that time, play moves on at the run's pace.
  test::ChildProcess replay({test::service_binary("ilm-monitor"), "--domain", std::to_string(kDomain),
                             "--replay", dir.path("run"), "--http",
                             "127.0.0.1:" + std::to_string(kReplayPort), "--no-foxglove"});
  const auto [replay_status, replay_err] =
      run_client("node " + clients + "check_replay.mjs http://127.0.0.1:" + std::to_string(kReplayPort) +
                     "/ --screenshot " + shots + "/replay.png",
                 dir.path("replay.json"), dir.path("replay.err"));
  EXPECT_TRUE(replay.running()) << "the replaying monitor died";
  ASSERT_EQ(replay_status, 0) << "check_replay.mjs: " << replay_err;
  std::ifstream replay_file(dir.path("replay.json"));
  const nlohmann::json steps = nlohmann::json::parse(replay_file);
  EXPECT_TRUE(steps["errors"].empty()) << steps["errors"].dump();
  const nlohmann::json& started = steps["started"]["replay"];
  const double length = started["end"].get<double>() - started["start"].get<double>();
  EXPECT_GT(length, 10.0) << "the recording holds the whole run";
  EXPECT_TRUE(started["playing"].get<bool>());
  EXPECT_TRUE(steps["started"]["bar_visible"].get<bool>());
  const auto at = [&](const char* step) { return steps[step]["replay"]["time"].get<double>(); };
  EXPECT_FALSE(steps["paused"]["replay"]["playing"].get<bool>());
  EXPECT_EQ(steps["paused"]["button"], "play");
  EXPECT_NEAR(at("paused_later"), at("paused"), 1e-9) << "the time moved while paused";
  const double target = steps["seek_target"].get<double>();
  EXPECT_NEAR(at("sought"), target, 0.05);  // the slider's step
  // The view as the run was then: the newest fused_state that had arrived by that time, one the
  // pipeline published (this test read it on DDS), stamped shortly before it.
  const nlohmann::json& sought = steps["sought"]["robot"];
  ASSERT_TRUE(sought["localized"].get<bool>()) << sought.dump();
  const long long sought_ns = std::llround(sought["stamp"].get<double>() * 1e9);
  const std::optional<msg::FusedState> then =
      fused_at(mutex, fused_by_stamp, sought_ns, sought["pose"]["x"].get<double>());
  ASSERT_TRUE(then) << "the replayed pose is no fused_state of the run";
  EXPECT_NEAR(sought["pose"]["x"].get<double>(), dds::from_msg(then->pose()).x, 1e-9);
  EXPECT_LE(sought["stamp"].get<double>(), at("sought"));
  EXPECT_GT(sought["stamp"].get<double>(), at("sought") - 0.5);
  const double advanced = at("played") - at("sought");
  std::printf("replay of %.1f s: paused at %.2f s, sought to %.2f s, 1 s of play advanced %.2f s\n", length,
              at("paused") - started["start"].get<double>(), target - started["start"].get<double>(),
              advanced);
  EXPECT_GT(advanced, 0.6);
  EXPECT_LT(advanced, 1.6);
}

}  // namespace
}  // namespace ilm
