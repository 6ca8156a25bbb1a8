// DDS-Security with real processes over loopback: a team's files from
// deploy/security/make-certs.sh, the services secured through the environment (what ilm-launch's
// `security:` section sets), and participants of this test as the intruders: one without
// security, one with a certificate from another CA (same team name, same subjects). They read
// nothing and inject nothing; a legitimate member, the control case, does both. A capture of the
// loopback interface shows that a marker value written in a pose never crosses it in clear, while
// it does with security off. A service with expired or unsigned permissions refuses to start and
// names the file. Scope team (team/pose protected) and scope all (every topic).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "child_process.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/participant.hpp"
#include "ilm/dds/team.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "loopback_capture.hpp"
#include "pipeline_processes.hpp"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;
using test::ChildProcess;

constexpr const char* kTeam = "bitbots";  // deploy/security/team.example.yaml

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// The team's files (and another CA's, and an expired set), made once for the suite.
class Security : public ::testing::Test {
 public:
  static void SetUpTestSuite() {
    dirs_ = new TempDir;
    make_certs(team_dir(), "");
    make_certs(other_ca_dir(), "");
    make_certs(expired_dir(), " --not-before 20200101000000 --not-after 20210101000000");
  }
  static void TearDownTestSuite() {
    delete dirs_;
    dirs_ = nullptr;
  }
  static void make_certs(const std::string& dir, const std::string& options) {
    const std::string command = test::source_path("deploy/security/make-certs.sh") + " " +
                                test::source_path("deploy/security/team.example.yaml") + " --out " + dir +
                                options + " > " + dir + ".log 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << text_of(dir + ".log");
  }
  static std::string team_dir() { return dirs_->path("team"); }
  static std::string other_ca_dir() { return dirs_->path("other_ca"); }
  static std::string expired_dir() { return dirs_->path("expired"); }

  /// The environment of a secured member (empty `dir`: security off).
  static std::vector<std::string> member_env(const std::string& dir, const std::string& member,
                                             const std::string& scope = "all") {
    if (dir.empty()) return {};
    return {"ILM_DDS_SECURITY_DIR=" + dir, "ILM_DDS_SECURITY_MEMBER=" + member,
            "ILM_DDS_SECURITY_SCOPE=" + scope, std::string("ILM_TEAM=") + kTeam};
  }
  /// `argv` run with `env` set, its stderr in `log`.
  static std::vector<std::string> with_env(const std::vector<std::string>& env,
                                           const std::vector<std::string>& argv, const std::string& log) {
    std::string command = "exec env";
    for (const auto& e : env) command += " " + e;
    for (const auto& a : argv) command += " " + a;
    return {"/bin/sh", "-c", command + " > " + log + " 2>&1"};
  }
  /// This process's participant as member `member` of `dir` (or unsecured with an empty dir).
  static std::unique_ptr<dds::Participant> participant_as(const std::string& dir, const std::string& member,
                                                          int domain, const std::string& scope = "all") {
    for (const char* name :
         {"ILM_DDS_SECURITY_DIR", "ILM_DDS_SECURITY_MEMBER", "ILM_DDS_SECURITY_SCOPE", "ILM_TEAM"})
      unsetenv(name);
    for (const std::string& entry : member_env(dir, member, scope)) {
      const auto eq = entry.find('=');
      setenv(entry.substr(0, eq).c_str(), entry.substr(eq + 1).c_str(), 1);
    }
    auto participant =
        std::make_unique<dds::Participant>(domain, dds::default_profiles_path(), "test_security");
    for (const char* name :
         {"ILM_DDS_SECURITY_DIR", "ILM_DDS_SECURITY_MEMBER", "ILM_DDS_SECURITY_SCOPE", "ILM_TEAM"})
      unsetenv(name);
    return participant;
  }

  static TempDir* dirs_;
};
TempDir* Security::dirs_ = nullptr;

TEST_F(Security, ServiceWithExpiredOrUnsignedPermissionsRefusesToStartNamingTheFile) {
  TempDir logs;
  // Expired: the window of make-certs.sh --not-after in the past.
  {
    ChildProcess fusion(with_env(
        member_env(expired_dir(), "robot1"),
        {test::service_binary("ilm-fusion"), "--domain", std::to_string(test::domain(0)), "--duration", "5"},
        logs.path("expired.log")));
    const auto status = fusion.wait_for_exit(5000ms);
    ASSERT_TRUE(status.has_value()) << "ilm-fusion started with expired permissions";
    EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 1);
    const std::string log = text_of(logs.path("expired.log"));
    EXPECT_NE(log.find(expired_dir() + "/permissions_robot1.all.smime"), std::string::npos) << log;
    EXPECT_NE(log.find("expired"), std::string::npos) << log;
  }
  // Unsigned: the plain XML in place of the S/MIME document.
  TempDir unsigned_dir;
  std::filesystem::copy(team_dir(), unsigned_dir.path("team"), std::filesystem::copy_options::recursive);
  const std::string dir = unsigned_dir.path("team");
  std::filesystem::copy_file(dir + "/permissions_robot1.all.xml", dir + "/permissions_robot1.all.smime",
                             std::filesystem::copy_options::overwrite_existing);
  ChildProcess solver(with_env(
      member_env(dir, "robot1"),
      {test::service_binary("ilm-solver"), "--domain", std::to_string(test::domain(0)), "--duration", "5"},
      logs.path("unsigned.log")));
  const auto status = solver.wait_for_exit(5000ms);
  ASSERT_TRUE(status.has_value()) << "ilm-solver started with unsigned permissions";
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 1);
  const std::string log = text_of(logs.path("unsigned.log"));
  EXPECT_NE(log.find(dir + "/permissions_robot1.all.smime"), std::string::npos) << log;
  EXPECT_NE(log.find("unsigned"), std::string::npos) << log;
}

/// Ground truth samples of a secured ilm-sim that a participant of this process takes in `window`.
int ground_truth_read(dds::Participant& participant, std::chrono::milliseconds window) {
  std::atomic<int> samples{0};
  {
    dds::Reader<msg::GroundTruth, msg::GroundTruthPubSubType> reader(
        participant, "sim/ground_truth",
        [&](const msg::GroundTruth&, const dds::fdds::SampleInfo&) { ++samples; });
    std::this_thread::sleep_for(
        window);  // the subject: what arrives in the window (nothing, for an intruder)
  }
  return samples;
}

/// Waits until a participant of this process reads a first ground truth sample: the secured
/// simulator is up (and an intruder's empty read then means something).
bool ground_truth_flows(dds::Participant& participant) {
  std::atomic<int> samples{0};
  dds::Reader<msg::GroundTruth, msg::GroundTruthPubSubType> reader(
      participant, "sim/ground_truth",
      [&](const msg::GroundTruth&, const dds::fdds::SampleInfo&) { ++samples; });
  return test::wait_until([&] { return samples > 0; }, 10s);
}

TEST_F(Security, IntrudersReadNothingAMemberReadsEverything) {
  constexpr int kDomain = test::domain(1);
  TempDir logs;
  ChildProcess sim(
      with_env(member_env(team_dir(), "robot1"),
               {test::service_binary("ilm-sim"), "--config", test::source_path("config/services/sim.yaml"),
                "--domain", std::to_string(kDomain), "--duration", "30"},
               logs.path("sim.log")));
  ASSERT_TRUE(ground_truth_flows(*participant_as(team_dir(), "robot2", kDomain)))
      << text_of(logs.path("sim.log"));
  int unsecured = 0, other_ca = 0, member = 0;
  {
    auto intruder = participant_as("", "", kDomain);
    unsecured = ground_truth_read(*intruder, 2500ms);
  }
  {
    auto intruder = participant_as(other_ca_dir(), "robot1", kDomain);
    other_ca = ground_truth_read(*intruder, 2500ms);
  }
  {
    auto teammate = participant_as(team_dir(), "robot2", kDomain);
    member = ground_truth_read(*teammate, 2500ms);
  }
  EXPECT_EQ(unsecured, 0);
  EXPECT_EQ(other_ca, 0);
  EXPECT_GT(member, 100) << text_of(logs.path("sim.log"));  // 100 Hz for 2.5 s, after the handshake
  std::printf("ground truth read in 2.5 s: no certificate %d, another CA %d, a team member %d\n", unsecured,
              other_ca, member);
}

/// robot1 of the team in scope team: its ilm-sim and its ilm-fusion, which shares team/pose and
/// holds its teammates' (reporting how many in its own team/pose).
struct SecuredRobot1 {
  SecuredRobot1(int domain, const TempDir& logs)
      : fusion(Security::with_env(
            Security::member_env(Security::team_dir(), "robot1", "team"),
            {test::service_binary("ilm-fusion"), "--domain", std::to_string(domain), "--team", kTeam,
             "--state-file", logs.path("fusion_state.json"), "--duration", "60"},
            logs.path("fusion.log"))),
        sim(Security::with_env(
            Security::member_env(Security::team_dir(), "robot1", "team"),
            {test::service_binary("ilm-sim"), "--config", test::source_path("config/services/sim.yaml"),
             "--domain", std::to_string(domain), "--duration", "60"},
            logs.path("sim.log"))) {}
  ChildProcess fusion, sim;
};

/// How many samples of robot1's team/pose a TeammatePoses reader of this process took in `window`.
std::size_t team_poses_read(dds::Participant& participant, std::chrono::milliseconds window) {
  dds::TeammatePoses teammates(participant, kTeam, "robot2");
  std::this_thread::sleep_for(window);  // the subject: what arrives in the window (nothing, for an intruder)
  return teammates.counts().received;
}

/// Waits until a participant of this process holds a first team/pose of robot1: its secured
/// fusion shares its pose (and an intruder's empty read then means something).
bool team_pose_flows(dds::Participant& participant) {
  dds::TeammatePoses teammates(participant, kTeam, "robot2");
  return test::wait_until([&] { return teammates.counts().received > 0; }, 10s);
}

TEST_F(Security, TeamPoseOfASecuredTeamReachesItsMembersOnly) {
  // The default scope: only team/* is protected; the robot's own pipeline stays plain (and cheap).
  constexpr int kDomain = test::domain(2);
  TempDir logs;
  SecuredRobot1 robot1(kDomain, logs);
  ASSERT_TRUE(team_pose_flows(*participant_as(team_dir(), "robot2", kDomain, "team")))
      << text_of(logs.path("fusion.log"));
  std::size_t unsecured = 0, other_ca = 0, member = 0;
  {
    auto intruder = participant_as("", "", kDomain, "team");
    unsecured = team_poses_read(*intruder, 2500ms);
  }
  {
    auto intruder = participant_as(other_ca_dir(), "robot2", kDomain, "team");
    other_ca = team_poses_read(*intruder, 2500ms);
  }
  {
    auto teammate = participant_as(team_dir(), "robot2", kDomain, "team");
    member = team_poses_read(*teammate, 2500ms);
  }
  EXPECT_EQ(unsecured, 0u);
  EXPECT_EQ(other_ca, 0u);
  EXPECT_GT(member, 10u) << text_of(logs.path("fusion.log"));  // 10 Hz for 2.5 s, after the handshake
  std::printf("robot1's team/pose read in 2.5 s: no certificate %zu, another CA %zu, teammate robot2 %zu\n",
              unsecured, other_ca, member);
}

/// Runs ilm-monitor as the bench laptop (with `args`, scope `scope`) while `write` runs in this
/// process, and returns its report (null when it wrote none).
template <class Write>
nlohmann::json monitor_report(const std::string& dir, int domain, const TempDir& logs,
                              const std::string& name, const std::vector<std::string>& args,
                              const std::string& scope, Write write) {
  const std::string out = logs.path(name);
  {
    std::vector<std::string> argv = {test::service_binary("ilm-monitor"),
                                     "--domain",
                                     std::to_string(domain),
                                     "--no-live",
                                     "--http",
                                     "",
                                     "--out",
                                     out,
                                     "--duration",
                                     "30"};
    argv.insert(argv.end(), args.begin(), args.end());
    ChildProcess monitor(Security::with_env(Security::member_env(dir, "bench", scope), argv, out + ".log"));
    // The monitor's start-up: secured as the bench, it shows what it discovered only in its report
    // at the end, so a fixed allowance before the writes it counts.
    std::this_thread::sleep_for(1s);
    write();
    monitor.signal(SIGTERM);
    if (!monitor.wait_for_exit(5000ms)) ADD_FAILURE() << "the monitor did not stop";
  }
  std::ifstream report(out + "/report.json");
  if (!report) {
    ADD_FAILURE() << "no report: " << text_of(out + ".log");
    return nullptr;
  }
  return nlohmann::json::parse(report);
}

/// How many ground truth samples a secured monitor took while `write` ran.
template <class Write>
int monitor_ground_truth(const std::string& dir, int domain, const TempDir& logs, const std::string& name,
                         Write write) {
  const nlohmann::json report = monitor_report(dir, domain, logs, name, {}, "all", write);
  return report.is_null() ? -1 : report["counts"]["sim/ground_truth"].get<int>();
}

/// Writes ground truth of robot1 at 100 Hz for `duration` with the marker as its x.
void write_ground_truth(dds::Participant& participant, double marker, std::chrono::milliseconds duration) {
  dds::Writer<msg::GroundTruth, msg::GroundTruthPubSubType> writer(participant, "sim/ground_truth");
  const auto end = std::chrono::steady_clock::now() + duration;
  while (std::chrono::steady_clock::now() < end) {
    msg::GroundTruth truth;
    truth.robot_id("robot1");
    truth.stamp(dds::to_stamp(dds::now_seconds()));
    truth.pose(dds::to_msg(Pose2{marker, 1.0, 0.5}));
    writer.write(truth);
    std::this_thread::sleep_for(10ms);  // the writes' rate: 100 Hz
  }
}

TEST_F(Security, IntrudersInjectNothingAndNoPoseCrossesTheWireInClear) {
  if (geteuid() != 0) GTEST_SKIP() << "the capture of the loopback interface needs root";
  constexpr int kDomain = test::domain(3);
  constexpr double kMarker = 3.1415926535897931;  // bytes that no other sample carries
  TempDir logs;
  const int from_unsecured = monitor_ground_truth(team_dir(), kDomain, logs, "unsecured", [&] {
    auto intruder = participant_as("", "", kDomain);
    write_ground_truth(*intruder, kMarker, 2000ms);
  });
  const int from_other_ca = monitor_ground_truth(team_dir(), kDomain, logs, "other_ca", [&] {
    auto intruder = participant_as(other_ca_dir(), "robot1", kDomain);
    write_ground_truth(*intruder, kMarker, 2000ms);
  });
  EXPECT_EQ(from_unsecured, 0);
  EXPECT_EQ(from_other_ca, 0);

  // A member's samples arrive, and the marker never crosses lo in clear...
  bool secured_in_clear = true;
  const int from_member = monitor_ground_truth(team_dir(), kDomain, logs, "member", [&] {
    auto teammate = participant_as(team_dir(), "robot2", kDomain);
    test::LoopbackCapture capture;
    write_ground_truth(*teammate, kMarker, 2000ms);
    secured_in_clear = capture.contains(test::bytes_of(kMarker));
  });
  EXPECT_GT(from_member, 50);
  EXPECT_FALSE(secured_in_clear) << "an encrypted pose crossed the loopback interface in clear";
  // ...while without security it does (the capture sees what it should).
  bool plain_in_clear = false;
  const int plain = monitor_ground_truth("", kDomain, logs, "plain", [&] {
    auto writer = participant_as("", "", kDomain);
    test::LoopbackCapture capture;
    write_ground_truth(*writer, kMarker, 2000ms);
    plain_in_clear = capture.contains(test::bytes_of(kMarker));
  });
  EXPECT_GT(plain, 50);
  EXPECT_TRUE(plain_in_clear) << "the capture missed a plain sample: it proves nothing";
  std::printf(
      "ground truth injected into a secured monitor: no certificate %d, another CA %d, a member %d; "
      "marker in clear on lo: secured %s, plain %s\n",
      from_unsecured, from_other_ca, from_member, secured_in_clear ? "yes" : "no",
      plain_in_clear ? "yes" : "no");
}

/// Writes team/pose of `robot` at 20 Hz for `duration`, with the marker as its x.
void write_team_pose(dds::Participant& participant, const std::string& robot, double marker,
                     std::chrono::milliseconds duration) {
  dds::TeamPosePublisher writer(participant, kTeam, robot);
  const auto end = std::chrono::steady_clock::now() + duration;
  while (std::chrono::steady_clock::now() < end) {
    writer.publish(dds::now_seconds(), Pose2{marker, -1.0, 0.25}, Eigen::Matrix3d::Identity() * 0.01, true,
                   "ilm");
    std::this_thread::sleep_for(50ms);  // the writes' rate: 20 Hz
  }
}

TEST_F(Security, NoIntruderInjectsATeammatePoseAndTeamPosesNeverCrossTheWireInClear) {
  if (geteuid() != 0) GTEST_SKIP() << "the capture of the loopback interface needs root";
  constexpr int kDomain = test::domain(4);
  constexpr double kMarker = 2.7182818284590451;
  TempDir logs;
  // robot1 (scope team): its fusion holds its teammates' team/pose and reports how many.
  SecuredRobot1 robot1(kDomain, logs);
  const std::vector<std::string> team_args = {"--team", kTeam};
  // Intruders write a fake teammate "robot9" while a secured bench monitor watches the team.
  const nlohmann::json attacked =
      monitor_report(team_dir(), kDomain, logs, "attacked", team_args, "team", [&] {
        {
          auto intruder = participant_as("", "", kDomain, "team");
          write_team_pose(*intruder, "robot9", kMarker, 2000ms);
        }
        auto intruder = participant_as(other_ca_dir(), "robot2", kDomain, "team");
        write_team_pose(*intruder, "robot9", kMarker, 2000ms);
      });
  // A real teammate, robot3, writes with the same marker while lo is captured.
  bool in_clear = true;
  const nlohmann::json joined = monitor_report(team_dir(), kDomain, logs, "joined", team_args, "team", [&] {
    auto teammate = participant_as(team_dir(), "robot3", kDomain, "team");
    test::LoopbackCapture capture;
    write_team_pose(*teammate, "robot3", kMarker, 2000ms);
    in_clear = capture.contains(test::bytes_of(kMarker));
  });
  ASSERT_FALSE(attacked.is_null());
  ASSERT_FALSE(joined.is_null());
  const auto& attacked_robots = attacked["team"]["robots"];
  EXPECT_FALSE(attacked_robots.contains("robot9"))
      << "the bench holds a fake teammate: " << attacked_robots.dump();
  ASSERT_TRUE(attacked_robots.contains("robot1")) << attacked_robots.dump();
  EXPECT_EQ(attacked_robots["robot1"]["max_teammates_held"].get<int>(), 0)
      << "robot1 held a fake teammate: " << attacked_robots["robot1"].dump();
  // The control: the member's pose reached both robot1 and the bench, and only encrypted.
  const auto& joined_robots = joined["team"]["robots"];
  ASSERT_TRUE(joined_robots.contains("robot3")) << joined_robots.dump();
  ASSERT_TRUE(joined_robots.contains("robot1")) << joined_robots.dump();
  EXPECT_EQ(joined_robots["robot1"]["max_teammates_held"].get<int>(), 1) << joined_robots["robot1"].dump();
  EXPECT_FALSE(in_clear) << "a team/pose crossed the loopback interface in clear";
  std::printf(
      "fake teammate injected by intruders: held by the bench %s, by robot1 %d; a real teammate: held by "
      "robot1 %d; marker in clear on lo: %s\n",
      attacked_robots.contains("robot9") ? "yes" : "no",
      attacked_robots["robot1"]["max_teammates_held"].get<int>(),
      joined_robots["robot1"]["max_teammates_held"].get<int>(), in_clear ? "yes" : "no");
}

}  // namespace
}  // namespace ilm
