// ilm-monitor's live view as a person reads it: the robot's line first, with the localization, the
// fused pose, its uncertainty, the solver and (with ground truth) the error of the samples given;
// a lost robot says so and for how long; without truth there is no error; the team's robots follow.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "live_view.hpp"

namespace ilm {
namespace {

using ::testing::AllOf;
using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

constexpr double kNow = 1000.0;

/// A localized robot at (1.25, -0.5) heading 30 deg, sigma 0.1 m (x) and 2 deg, on solver ilm.
MonitorSnapshot localized_robot() {
  MonitorSnapshot s;
  FusedView f;
  f.stamp = kNow - 0.02;
  f.arrival = kNow - 0.01;
  f.pose = Pose2{1.25, -0.5, 30.0 * M_PI / 180.0};
  f.covariance.diagonal() << 0.1 * 0.1, 0.05 * 0.05, std::pow(2.0 * M_PI / 180.0, 2);
  f.localized = true;
  f.solver = "ilm";
  s.fused = f;
  s.localized_change = kNow - 12.0;
  s.fused_error = PoseError{0.07, 1.5};
  return s;
}

std::vector<std::string> lines_of(const MonitorSnapshot& s) {
  LiveView view(stdout, "robot1");
  return view.lines(s, kNow);
}

TEST(LiveView, TheRobotLineComesFirstWithPoseSigmasSolverAndError) {
  MonitorSnapshot s = localized_robot();
  s.processes["ilm-fusion"].last_stamp = kNow;
  s.counts["fused_state"] = 10;
  const std::vector<std::string> lines = lines_of(s);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(
      lines[0],
      "robot1: localized for 12 s, x 1.25 y -0.50 m, heading 30.0 deg, sigma 0.10 m 2.0 deg, solver ilm, "
      "error 0.07 m 1.5 deg");
  // The processes and the topics come after it.
  ASSERT_GE(lines.size(), 3u);
  EXPECT_THAT(lines[1], StartsWith("processes: ilm-fusion"));
  EXPECT_THAT(lines[2], StartsWith("topics [Hz]: fused_state"));
}

TEST(LiveView, PositionSigmaIsTheErrorEllipsesSemiMajorAxis) {
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  // Eigenvalues of [[0.05, 0.03], [0.03, 0.05]] are 0.08 and 0.02.
  c(0, 0) = c(1, 1) = 0.05;
  c(0, 1) = c(1, 0) = 0.03;
  c(2, 2) = std::pow(5.0 * M_PI / 180.0, 2);
  EXPECT_NEAR(position_sigma(c), std::sqrt(0.08), 1e-12);
  EXPECT_NEAR(heading_sigma_deg(c), 5.0, 1e-12);
}

TEST(LiveView, ALostRobotSaysForHowLongAndShowsNoError) {
  LiveView view(stdout, "robot1");
  MonitorSnapshot s = localized_robot();
  EXPECT_THAT(view.lines(s, kNow)[0], StartsWith("robot1: localized for 12 s"));
  // Its fusion restarted 2.5 s ago: not localized, after having been.
  s.fused->localized = false;
  s.fused->solver = "";
  s.localized_change = kNow + 1.0 - 2.5;
  s.fused_error.reset();
  const std::string line = view.lines(s, kNow + 1.0)[0];
  EXPECT_THAT(line, AllOf(StartsWith("robot1: LOST for 2.5 s, x 1.25 y -0.50 m"), HasSubstr("solver none"),
                          Not(HasSubstr("error"))));
}

TEST(LiveView, ARobotNotYetLocalizedIsNotCalledLost) {
  MonitorSnapshot s = localized_robot();
  s.fused->localized = false;
  s.fused_error.reset();
  EXPECT_THAT(lines_of(s)[0], StartsWith("robot1: NOT LOCALIZED yet, x 1.25"));
}

TEST(LiveView, WithoutGroundTruthThereIsNoErrorColumn) {
  MonitorSnapshot s = localized_robot();
  s.fused_error.reset();  // a real robot: no sim/ground_truth
  const std::string line = lines_of(s)[0];
  EXPECT_THAT(line, HasSubstr("sigma 0.10 m 2.0 deg, solver ilm"));
  EXPECT_THAT(line, Not(HasSubstr("error")));
}

TEST(LiveView, BeforeAnyFusedStateItSaysSo) {
  EXPECT_EQ(lines_of(MonitorSnapshot{})[0], "robot1: no fused_state yet");
}

TEST(LiveView, ASilentFusionShowsHowLongItHasBeenSilent) {
  MonitorSnapshot s = localized_robot();
  s.fused->arrival = kNow - 4.0;
  EXPECT_THAT(lines_of(s)[0], HasSubstr("(no fused_state for 4.0 s)"));
}

TEST(LiveView, EachTeamRobotHasItsLineAfterTheWatchedOne) {
  MonitorSnapshot s = localized_robot();
  s.team = "team1";
  s.team_members = {"robot1", "robot2", "robot3"};
  Teammate own;
  own.sample.robot_id = "robot1";
  own.age = 0.04;
  Teammate mate;
  mate.sample.robot_id = "robot2";
  mate.sample.pose = Pose2{-2.0, 1.0, -M_PI / 2.0};
  mate.sample.covariance.diagonal() << 0.04, 0.01, std::pow(3.0 * M_PI / 180.0, 2);
  mate.sample.localized = true;
  mate.sample.active_solver = "ilm-backup";
  mate.sample.stamp = kNow - 0.05;
  mate.age = 0.05;
  s.teammates = {own, mate};
  s.team_localization["robot2"] = TeamLocalization{kNow - 30.0, true, true};
  s.team_errors["robot2"] = PoseError{0.12, 2.5};
  const std::vector<std::string> lines = lines_of(s);
  ASSERT_GE(lines.size(), 4u);
  EXPECT_THAT(lines[0], StartsWith("robot1: localized for 12 s"));
  EXPECT_EQ(lines[1], "team1/robot1: team/pose age 0.040 s");
  EXPECT_EQ(
      lines[2],
      "team1/robot2: localized for 30 s, x -2.00 y 1.00 m, heading -90.0 deg, sigma 0.20 m 3.0 deg, solver "
      "ilm-backup, error 0.12 m 2.5 deg, age 0.050 s");
  EXPECT_EQ(lines[3], "team1/robot3: NOT HELD (no team/pose within its max age)");
}

TEST(LiveView, ALostTeammateSaysSo) {
  MonitorSnapshot s = localized_robot();
  s.team = "team1";
  s.team_members = {"robot2"};
  Teammate mate;
  mate.sample.robot_id = "robot2";
  mate.sample.localized = false;
  mate.sample.stamp = kNow - 0.05;
  s.teammates = {mate};
  s.team_localization["robot2"] = TeamLocalization{kNow - 75.0, false, true};
  s.team_errors["robot2"] = PoseError{3.0, 90.0};  // the error of a lost robot's pose is not shown
  const std::string line = lines_of(s)[1];
  EXPECT_THAT(line, StartsWith("team1/robot2: LOST for 1 min 15 s"));
  EXPECT_THAT(line, Not(HasSubstr("error")));
}

TEST(LiveView, ASolverChangeOrASilentSolverGetsALine) {
  MonitorSnapshot s = localized_robot();
  s.source_changes = {{kNow - 20.0, "ilm", 0.0}};
  s.last_estimate_arrival = kNow - 0.05;
  EXPECT_THAT(lines_of(s), Not(Contains(HasSubstr("pose_estimate from"))));  // nothing to tell
  s.source_changes.push_back({kNow - 5.0, "ilm-backup", 0.2});
  EXPECT_THAT(lines_of(s), Contains("pose_estimate from ilm-backup, 1 solver change"));
  s.last_estimate_arrival = kNow - 3.0;
  EXPECT_THAT(lines_of(s), Contains("pose_estimate from ilm-backup, none for 3.0 s, 1 solver change"));
}

TEST(LiveView, OnATerminalEachRedrawGoesBackOverThePreviousOne) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  std::FILE* terminal = std::fopen(ptsname(master), "w");
  ASSERT_NE(terminal, nullptr);
  {
    LiveView view(terminal, "robot1");
    view.update(localized_robot(), kNow);
    view.update(localized_robot(), kNow + 1.0);
  }
  std::fclose(terminal);
  std::string text;
  char buffer[4096];
  for (ssize_t n; (n = read(master, buffer, sizeof buffer)) > 0;)
    text.append(buffer, static_cast<std::size_t>(n));
  close(master);
  // Two frames, each bracketed as a synchronized update; the second moves the cursor back up over
  // the header and the lines of the first.
  const std::string begin = kFrameBegin, end = kFrameEnd;
  ASSERT_EQ(text.rfind(begin, 0), 0u) << text;
  const std::size_t second = text.find(begin, begin.size());
  ASSERT_NE(second, std::string::npos) << text;
  const std::size_t first_lines = LiveView(stdout, "robot1").lines(localized_robot(), kNow).size() + 1;
  EXPECT_EQ(text.find("\r\033[" + std::to_string(first_lines) + "A\033[J", second), second + begin.size());
  EXPECT_THAT(text, HasSubstr("robot1: localized for 12 s"));
  EXPECT_THAT(text, Not(HasSubstr("ilm-monitor status:")));
  EXPECT_NE(text.find(end), std::string::npos);
}

TEST(LiveView, OnANarrowTerminalLongLinesBreakAfterACommaAndNothingIsCutOff) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  winsize size{};
  size.ws_col = 60;
  size.ws_row = 30;
  ASSERT_EQ(ioctl(master, TIOCSWINSZ, &size), 0);
  std::FILE* terminal = std::fopen(ptsname(master), "w");
  ASSERT_NE(terminal, nullptr);
  LiveView(terminal, "robot1").update(localized_robot(), kNow);
  std::fclose(terminal);
  std::string text;
  char buffer[4096];
  for (ssize_t n; (n = read(master, buffer, sizeof buffer)) > 0;)
    text.append(buffer, static_cast<std::size_t>(n));
  close(master);
  std::vector<std::string> lines;
  for (std::size_t from = 0, eol; (eol = text.find('\n', from)) != std::string::npos; from = eol + 1)
    lines.push_back(text.substr(from, eol - from));
  for (std::string& line : lines)
    if (!line.empty() && line.back() == '\r') line.pop_back();  // the pty's \r\n
  ASSERT_GE(lines.size(), 4u) << text;
  EXPECT_EQ(lines[1], "robot1: localized for 12 s, x 1.25 y -0.50 m,");
  EXPECT_EQ(lines[2], "    heading 30.0 deg, sigma 0.10 m 2.0 deg, solver ilm,");
  EXPECT_EQ(lines[3], "    error 0.07 m 1.5 deg");
  for (const std::string& line : lines) EXPECT_LE(line.size(), 59u) << line;
}

TEST(LiveView, OnAPipeItPrintsPlainLinesWithoutEscapes) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  LiveView view(file, "robot1");
  view.update(localized_robot(), kNow);
  view.update(localized_robot(), kNow + 1.0);
  std::rewind(file);
  std::string text;
  for (int c; (c = std::fgetc(file)) != EOF;) text += static_cast<char>(c);
  std::fclose(file);
  EXPECT_THAT(text, StartsWith("ilm-monitor status:\n  robot1: localized for 12 s"));
  EXPECT_EQ(text.find('\033'), std::string::npos);
}

}  // namespace
}  // namespace ilm
