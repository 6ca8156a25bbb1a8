// The monitor's live view in a real browser: the simulated pipeline of config/deploy/sim.yaml as
// real processes, the monitor serving its page on a port of this test's own, and headless
// Chromium (Debian's chromium, driven by puppeteer-core: tools/web-check/check_live_view.mjs)
// opening it. The page must draw the field of the field file, keep up with the monitor's pushes
// (at least 10 states a second drawn), load nothing from anywhere but the monitor, and show the
// values the pipeline published: the fused pose of a fused_state this test saw on DDS with the
// same stamp, the truth beside it, and the frame's detections joined to landmarks of their type.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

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

TEST(WebView, ChromiumShowsThePipelinesFusedPoseTruthAndMatchesLive) {
  const TempDir dir;
  std::mutex mutex;
  std::map<long long, msg::FusedState> fused_by_stamp;  // [ns]
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_web_view");
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused(
      participant, "fused_state",
      [&](const msg::FusedState& s, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        fused_by_stamp[static_cast<long long>(s.stamp().sec()) * 1000000000LL + s.stamp().nanosec()] = s;
      },
      dds::keeping(test::kEveryFusedState));
  std::vector<std::unique_ptr<test::ChildProcess>> processes;
  for (auto [name, argv] : test::sim_pipeline_commands(kDomain, dir.path("run"), "")) {
    if (name == "ilm-monitor")
      for (std::size_t i = 0; i + 1 < argv.size(); ++i)
        if (argv[i] == "--http") argv[i + 1] = "127.0.0.1:" + std::to_string(kHttpPort);
    processes.push_back(std::make_unique<test::ChildProcess>(argv));
  }
  std::this_thread::sleep_for(12s);  // start-up, 2 s on the touch line, localized and walking

  const std::string url = "http://127.0.0.1:" + std::to_string(kHttpPort) + "/";
  const std::string out = dir.path("seen.json"), err = dir.path("seen.err");
  const std::string command = "node " + std::string(ILM_SOURCE_DIR) +
                              "/tools/web-check/check_live_view.mjs " + url + " --seconds 4 > " + out +
                              " 2> " + err;
  const int status = std::system(command.c_str());
  for (auto& p : processes) EXPECT_TRUE(p->running()) << "a process of the pipeline died";
  processes.clear();
  std::ifstream err_file(err);
  const std::string err_text((std::istreambuf_iterator<char>(err_file)), std::istreambuf_iterator<char>());
  ASSERT_EQ(status, 0) << command << ": " << err_text;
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
  msg::FusedState published;
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = fused_by_stamp.lower_bound(stamp_ns - 1000);  // the JSON double's rounding: < 1 us
    ASSERT_TRUE(it != fused_by_stamp.end() && std::abs(it->first - stamp_ns) < 1000)
        << "no fused_state with the page's stamp " << stamp_ns;
    published = it->second;
  }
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
}

}  // namespace
}  // namespace ilm
