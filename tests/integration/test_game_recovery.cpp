// A scripted game on the running system: config/deploy/sim_game.yaml's processes (ilm-sim playing
// a game script and sending its GameController packets over 127.0.0.1 UDP, ilm-gamecontroller,
// perception, solver, fusion, monitor) started by ilm-launch on the test's own domain and UDP
// port, with a shorter script of each event kind: a penalty (carried to the touch line, put back
// by hand half a metre from the re-entry point),
// a kidnap without notice (a push: 1.2 m and turned by 1.5 rad, where the robot happens to be),
// and the half-time placement on the own half. The monitor's report.json must show each one
// recovered within the targets (an unpenalize under 2 s, a kidnap under 5 s) and no mirror pose.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "child_process.hpp"
#include "ilm/config/game_script.hpp"
#include "ilm/config/sim_config.hpp"
#include "ilm/core/model/field_map.hpp"
#include "ilm/sim/scripted_motion.hpp"
#include "ilm/sim/simulated_robot.hpp"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;

constexpr double kKidnapTime = 24.0, kDuration = 42.0;

/// The game without its kidnap, and the kidnap: 1.2 m to the robot's left and turned 1.5 rad
/// from wherever the game has walked it by then.
std::string game_script(const std::string& dir) {
  const std::string events = R"(version: 19
team_number: 7
opponent_team_number: 12
player_number: 3
events:
  - {t: 0, state: initial}
  - {t: 1, state: ready}
  - {t: 3, state: set}
  - {t: 4, state: playing}
  - {t: 10, penalize: pushing, put_back: {x: -4.4, y: 4.45, theta: -1.35}}
  - {t: 15, unpenalize: true}
  - {t: 30, state: finished}
  - {t: 32, state: initial, half: second, place: {x: -3.1, y: -4.4, theta: 1.8}}
  - {t: 33, state: ready}
  - {t: 35, state: set}
  - {t: 36, state: playing}
)";
  std::ofstream(dir + "/game.yaml") << events;
  SimConfig config;
  config.game_script = dir + "/game.yaml";
  const sim::SimulatedRobot robot(FieldMap::from_dimensions(FieldDimensions::adult_size()), config);
  const sim::ScriptedMotion motion(robot.trajectory(), load_game_script(config.game_script), config.speed,
                                   config.turn_rate);
  const Pose2 at = motion.at(kKidnapTime).pose;
  const Pose2 pushed = at.compose(Pose2{0.0, 1.2, 1.5});
  std::ostringstream kidnap;
  kidnap << "  - {t: " << kKidnapTime << ", move: {x: " << pushed.x << ", y: " << pushed.y
         << ", theta: " << pushed.theta << "}}\n";
  // In time order: after the unpenalize at 15, before FINISHED at 30.
  std::string text = events;
  text.insert(text.find("  - {t: 30, state: finished}"), kidnap.str());
  return text;
}

TEST(GameRecovery, EveryPenaltyKidnapAndPlacementIsRecoveredWithoutTheMirror) {
  const TempDir dir;
  const int domain = test::domain(0);
  const int port = 30000 + 10 * domain;
  std::ofstream(dir.path("game.yaml")) << game_script(dir.path(""));
  std::ofstream(dir.path("sim.yaml"))
      << "shape: rectangle\nduration: " << kDuration << "\ngame_script: " << dir.path("game.yaml") << "\n";
  // The shipped deployment with the test's sim file and UDP port.
  std::string deployment = read_file(std::string(ILM_SOURCE_DIR) + "/config/deploy/sim_game.yaml");
  deployment =
      std::regex_replace(deployment, std::regex("config/services/sim_game\\.yaml"), dir.path("sim.yaml"));
  deployment =
      std::regex_replace(deployment, std::regex("127\\.0\\.0\\.1:3838"), "127.0.0.1:" + std::to_string(port));
  deployment = std::regex_replace(deployment, std::regex("--port, \"3838\""),
                                  "--port, \"" + std::to_string(port) + "\"");
  ASSERT_NE(deployment.find(dir.path("sim.yaml")), std::string::npos);
  ASSERT_NE(deployment.find(":" + std::to_string(port)), std::string::npos);
  std::ofstream(dir.path("deploy.yaml")) << deployment;

  test::ChildProcess launcher({test::tool_binary("ilm-launch"), dir.path("deploy.yaml"), "--duration",
                               std::to_string(static_cast<int>(kDuration) + 3), "--domain",
                               std::to_string(domain), "--out", dir.path("run")});
  const auto status = launcher.wait_for_exit(90s);
  ASSERT_TRUE(status.has_value()) << "ilm-launch did not end after its duration";
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << "a process of the game died";

  const nlohmann::json report = nlohmann::json::parse(read_file(dir.path("run/report.json")));
  // The game as the GameController sent it: both halves, the penalty and its end.
  bool second_half = false, penalized = false;
  for (const auto& g : report["game_states"]) {
    second_half = second_half || !g["first_half"].get<bool>();
    penalized = penalized || g["penalized"].get<bool>();
  }
  EXPECT_TRUE(second_half);
  EXPECT_TRUE(penalized);
  std::map<std::string, int> seen;
  for (const auto& r : report["recoveries"]) {
    const std::string event = r["event"];
    ++seen[event];
    SCOPED_TRACE(event + " " + r.dump());
    ASSERT_TRUE(r["recovered"].get<bool>());
    EXPECT_FALSE(r["mirror_taken"].get<bool>());
    const double after = r["recovery_s"];
    // Braces: EXPECT_* is an if/else of its own.
    if (event == "unpenalized") {
      EXPECT_LT(after, 2.0);
    } else {
      EXPECT_LT(after, 5.0);  // kidnapped, placed
    }
  }
  EXPECT_EQ(seen["unpenalized"], 1);
  EXPECT_EQ(seen["kidnapped"], 1);
  EXPECT_EQ(seen["placed"], 1);
}

}  // namespace
}  // namespace ilm
