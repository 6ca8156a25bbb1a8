// The teammate table behind ilm::dds::TeammatePoses (team/pose, docs/team-and-security.md): who is held,
// for how long, which samples are refused and why, and the published quality figure. The time is
// passed in, so nothing here waits.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "ilm/core/team/standing_teammates.hpp"
#include "ilm/core/team/teammate_table.hpp"

namespace ilm {
namespace {

constexpr double kNow = 1000.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TeammateSample sample(const std::string& robot, double stamp, double x = 1.0) {
  TeammateSample s;
  s.robot_id = robot;
  s.team = "team1";
  s.stamp = stamp;
  s.pose = {x, -2.0, 0.5};
  s.covariance = Eigen::Matrix3d::Identity() * 0.01;
  s.localized = true;
  s.quality = team_pose_quality(s.covariance, true);
  s.active_solver = "ilm";
  return s;
}

TEST(TeammateTable, HoldsTheNewestPoseOfEveryTeammateWithItsAge) {
  TeammateTable table("team1", "robot1");
  EXPECT_EQ(table.offer(sample("robot2", kNow - 0.10, 1.0), kNow), TeammateOffer::Taken);
  EXPECT_EQ(table.offer(sample("robot3", kNow - 0.05, 2.0), kNow), TeammateOffer::Taken);
  EXPECT_EQ(table.offer(sample("robot2", kNow - 0.02, 3.0), kNow), TeammateOffer::Taken);
  const std::vector<Teammate> mates = table.latest(kNow + 0.01);
  ASSERT_EQ(mates.size(), 2u);
  EXPECT_EQ(mates[0].sample.robot_id, "robot2");
  EXPECT_DOUBLE_EQ(mates[0].sample.pose.x, 3.0);  // the newer of its two samples
  EXPECT_NEAR(mates[0].age, 0.03, 1e-9);
  EXPECT_EQ(mates[0].sample.active_solver, "ilm");
  EXPECT_TRUE(mates[0].sample.localized);
  EXPECT_EQ(mates[1].sample.robot_id, "robot3");
  EXPECT_NEAR(mates[1].age, 0.06, 1e-9);
}

TEST(TeammateTable, IgnoresTheOwnRobotAndOtherTeams) {
  TeammateTable table("team1", "robot1");
  EXPECT_EQ(table.offer(sample("robot1", kNow), kNow), TeammateOffer::Own);
  TeammateSample other = sample("robot9", kNow);
  other.team = "other";
  EXPECT_EQ(table.offer(other, kNow), TeammateOffer::OtherTeam);
  EXPECT_TRUE(table.latest(kNow).empty());
  EXPECT_EQ(table.count(TeammateOffer::Own), 1u);
  EXPECT_EQ(table.count(TeammateOffer::OtherTeam), 1u);
}

TEST(TeammateTable, WithoutOwnRobotEveryRobotOfTheTeamIsHeld) {
  TeammateTable table("team1", "");  // a bench monitor
  EXPECT_EQ(table.offer(sample("robot1", kNow), kNow), TeammateOffer::Taken);
  EXPECT_EQ(table.latest(kNow).size(), 1u);
}

TEST(TeammateTable, DropsATeammateOnceItsNewestSampleIsOlderThanMaxAge) {
  TeammateTableConfig config;
  config.max_age = 0.5;
  TeammateTable table("team1", "robot1", config);
  table.offer(sample("robot2", kNow), kNow);
  table.offer(sample("robot3", kNow + 0.3), kNow + 0.3);
  EXPECT_EQ(table.latest(kNow + 0.5).size(), 2u);  // exactly max_age: still held
  const std::vector<Teammate> later = table.latest(kNow + 0.51);
  ASSERT_EQ(later.size(), 1u);
  EXPECT_EQ(later[0].sample.robot_id, "robot3");
  EXPECT_TRUE(table.latest(kNow + 0.81).empty());
  // Forgotten, not hidden: a new sample brings it back, an old one does not.
  EXPECT_EQ(table.offer(sample("robot2", kNow + 0.9), kNow + 0.9), TeammateOffer::Taken);
  EXPECT_EQ(table.latest(kNow + 0.9).size(), 1u);
}

TEST(TeammateTable, RefusesSamplesAlreadyTooOldAndReorderedOnes) {
  TeammateTable table("team1", "robot1");
  EXPECT_EQ(table.offer(sample("robot2", kNow - 0.6), kNow), TeammateOffer::Stale);
  EXPECT_EQ(table.offer(sample("robot2", kNow - 0.1, 5.0), kNow), TeammateOffer::Taken);
  EXPECT_EQ(table.offer(sample("robot2", kNow - 0.2, 6.0), kNow), TeammateOffer::Older);
  const std::vector<Teammate> mates = table.latest(kNow);
  ASSERT_EQ(mates.size(), 1u);
  EXPECT_DOUBLE_EQ(mates[0].sample.pose.x, 5.0);
}

TEST(TeammateTable, FutureStampsWithinToleranceHaveAgeZeroBeyondAreMalformed) {
  TeammateTable table("team1", "robot1");
  EXPECT_EQ(table.offer(sample("robot2", kNow + 0.2), kNow), TeammateOffer::Taken);
  const std::vector<Teammate> mates = table.latest(kNow);
  ASSERT_EQ(mates.size(), 1u);
  EXPECT_DOUBLE_EQ(mates[0].age, 0.0);
  EXPECT_EQ(table.offer(sample("robot3", kNow + 5.0), kNow), TeammateOffer::Malformed);
}

struct MalformedCase {
  std::string name;
  void (*spoil)(TeammateSample&);
};

class TeammateTableMalformed : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(TeammateTableMalformed, IsDroppedAndCounted) {
  TeammateTable table("team1", "robot1");
  TeammateSample s = sample("robot2", kNow);
  GetParam().spoil(s);
  EXPECT_EQ(table.offer(s, kNow), TeammateOffer::Malformed);
  EXPECT_EQ(table.count(TeammateOffer::Malformed), 1u);
  EXPECT_TRUE(table.latest(kNow).empty());
}

INSTANTIATE_TEST_SUITE_P(
    Samples, TeammateTableMalformed,
    ::testing::Values(MalformedCase{"EmptyRobotId", [](TeammateSample& s) { s.robot_id.clear(); }},
                      MalformedCase{"NanX", [](TeammateSample& s) { s.pose.x = kNaN; }},
                      MalformedCase{
                          "InfiniteHeading",
                          [](TeammateSample& s) { s.pose.theta = std::numeric_limits<double>::infinity(); }},
                      MalformedCase{"NanStamp", [](TeammateSample& s) { s.stamp = kNaN; }},
                      MalformedCase{"NanCovariance", [](TeammateSample& s) { s.covariance(1, 2) = kNaN; }},
                      MalformedCase{"QualityAboveOne", [](TeammateSample& s) { s.quality = 1.5; }},
                      MalformedCase{"NegativeQuality", [](TeammateSample& s) { s.quality = -0.1; }},
                      MalformedCase{"NanQuality", [](TeammateSample& s) { s.quality = kNaN; }}),
    [](const ::testing::TestParamInfo<MalformedCase>& param_info) { return param_info.param.name; });

TEST(TeamPoseQuality, IsZeroUnlessLocalizedAndFallsWithTheCovariance) {
  const Eigen::Matrix3d certain = Eigen::Matrix3d::Zero();
  EXPECT_DOUBLE_EQ(team_pose_quality(certain, true), 1.0);
  EXPECT_DOUBLE_EQ(team_pose_quality(certain, false), 0.0);
  Eigen::Matrix3d broken = certain;
  broken(0, 0) = kNaN;
  EXPECT_DOUBLE_EQ(team_pose_quality(broken, true), 0.0);
  const Eigen::Matrix3d at_reference = Eigen::Vector3d(0.09, 0.09, 0.0).asDiagonal();  // 0.3 m
  EXPECT_NEAR(team_pose_quality(at_reference, true), 0.5, 1e-12);
  double previous = 1.0;
  for (const double sigma : {0.05, 0.1, 0.3, 1.0, 3.0}) {
    const Eigen::Matrix3d c = Eigen::Vector3d(sigma * sigma, sigma * sigma, 0.01).asDiagonal();
    const double q = team_pose_quality(c, true);
    EXPECT_GT(q, 0.0) << sigma;
    EXPECT_LT(q, previous) << sigma;
    previous = q;
  }
}

TEST(TeamName, OnlyPlainNamesMakePartitions) {
  EXPECT_TRUE(valid_team_name("team1"));
  EXPECT_TRUE(valid_team_name("Bit-Bots_2"));
  EXPECT_TRUE(valid_team_name(std::string(32, 'a')));
  EXPECT_FALSE(valid_team_name(""));
  EXPECT_FALSE(valid_team_name(std::string(33, 'a')));
  // Partition wildcards would match other teams' partitions.
  for (const char* bad : {"*", "team?", "te[a]m", "a b", "x/y"}) EXPECT_FALSE(valid_team_name(bad)) << bad;
}

TEST(StandingTeammates, OnlyLocalizedSharpAndFreshTeammatesStandWhereTheySay) {
  // Only those the tracker may rely on to rule a spot out (Tracker::set_teammates()): a vague or
  // stale pose, one not localized or not finite would decide for the robot with its own error.
  const auto mate = [](const std::string& robot, double sigma, bool localized, double age) {
    Teammate t{sample(robot, 0.0), age};
    t.sample.covariance = Eigen::Matrix3d::Identity() * sigma * sigma;
    t.sample.localized = localized;
    return t;
  };
  std::vector<Teammate> team{mate("sharp", 0.05, true, 0.1), mate("vague", 0.4, true, 0.1),
                             mate("lost", 0.05, false, 0.1), mate("stale", 0.05, true, 0.45),
                             mate("edge", 0.15, true, 0.3)};
  Teammate broken = mate("broken", 0.05, true, 0.1);
  broken.sample.covariance(0, 0) = std::numeric_limits<double>::quiet_NaN();
  team.push_back(broken);
  const std::vector<Eigen::Vector2d> standing = standing_teammates(team);
  ASSERT_EQ(standing.size(), 2u);  // sharp and edge (at the limits)
  EXPECT_EQ(standing[0], team[0].sample.pose.translation());
  StandingTeammatesConfig strict;
  strict.max_position_sigma = 0.1;
  EXPECT_EQ(standing_teammates(team, strict).size(), 1u);
}

}  // namespace
}  // namespace ilm
