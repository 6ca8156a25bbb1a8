// The same settings and seed give the same simulated robot offline and live: the log that
// ilm-make-sample-log writes holds, frame for frame and sample for sample, the detections and
// odometry of the sim::SimulatedRobot that ilm-sim publishes from, with the settings resolved as
// ilm-sim resolves its command line (SimCommandLine). And the detections do not depend on the
// odometry: each has its own random stream.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "ilm/config/field_config.hpp"
#include "ilm/config/sim_command_line.hpp"
#include "ilm/recording/jsonl_log.hpp"
#include "ilm/sim/simulated_robot.hpp"
#include "temp_dir.hpp"

namespace ilm {
namespace {

/// The settings ilm-sim would run with for `args` (its SimConfig options and --config).
SimConfig live_settings(const std::vector<std::string>& args) {
  CLI::App cli;
  SimCommandLine settings;
  settings.add_to(cli);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses a reversed vector
  cli.parse(reversed);
  return settings.resolve();
}

std::vector<recording::Record> offline_log(const TempDir& dir, const std::vector<std::string>& args) {
  const std::string path = dir.path("log.jsonl");
  std::string command = std::string(ILM_MAKE_SAMPLE_LOG) + " --out " + path;
  for (const std::string& a : args) command += " " + a;
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream in(path);
  std::vector<recording::Record> records;
  for (std::string line; std::getline(in, line);) {
    recording::Record r;
    EXPECT_FALSE(parse_line(line, r).has_value()) << line;
    records.push_back(r);
  }
  return records;
}

std::vector<recording::FrameRecord> frames_of(const std::vector<recording::Record>& records) {
  std::vector<recording::FrameRecord> frames;
  for (const recording::Record& r : records)
    if (r.kind == recording::Record::Kind::Frame) frames.push_back(r.frame);
  return frames;
}

/// Every record of the offline log against the live robot's samples, in order.
void expect_log_is_the_live_robot(const std::vector<std::string>& args) {
  SCOPED_TRACE(::testing::PrintToString(args));
  const TempDir dir;
  const std::vector<recording::Record> log = offline_log(dir, args);
  const SimConfig config = live_settings(args);
  ASSERT_TRUE(config.laps > 0.0 || config.duration > 0.0) << "give the test's runs an end";
  const FieldMap map = config.field.empty() ? FieldMap::from_dimensions(FieldDimensions::adult_size())
                                            : load_field_map(config.field);
  sim::SimulatedRobot robot(map, config);
  std::size_t k = 0, frames = 0, detections = 0;
  while (!robot.finished()) {
    const sim::SimulatedInstant due = robot.next();
    const double t = static_cast<double>(due.t_ns) * 1e-9;
    if (due.odometry) {
      ASSERT_LT(k, log.size());
      ASSERT_EQ(log[k].kind, recording::Record::Kind::Odometry) << "record " << k;
      EXPECT_EQ(log[k].odometry.t, t);
      EXPECT_EQ(log[k].odometry.odometry.v_forward, due.odometry->v_forward);
      EXPECT_EQ(log[k].odometry.odometry.v_side, due.odometry->v_side);
      EXPECT_EQ(log[k].odometry.odometry.yaw_rate, due.odometry->yaw_rate);
      ++k;
    }
    if (due.frame) {
      ASSERT_LT(k, log.size());
      ASSERT_EQ(log[k].kind, recording::Record::Kind::Frame) << "record " << k;
      const recording::FrameRecord& f = log[k].frame;
      EXPECT_EQ(f.t, t);
      ASSERT_EQ(f.landmarks.size(), due.frame->size()) << "frame at t=" << t;
      for (std::size_t i = 0; i < f.landmarks.size(); ++i) {
        EXPECT_EQ(f.landmarks[i].type, (*due.frame)[i].observation.type);
        EXPECT_EQ(f.landmarks[i].p_body, (*due.frame)[i].observation.p_body) << "frame at t=" << t;
      }
      ASSERT_TRUE(f.ground_truth.has_value());
      EXPECT_EQ(f.ground_truth->translation(), due.truth.pose.translation());
      detections += f.landmarks.size();
      ++frames;
      ++k;
    }
  }
  EXPECT_EQ(k, log.size()) << "the offline log goes on past the live robot's end";
  EXPECT_GT(frames, 50u);
  EXPECT_GT(detections, 5 * frames) << "too few detections to compare";
}

TEST(SimOfflineLive, TheLogOfTheDefaultsIsTheLiveRobots) {
  expect_log_is_the_live_robot({"--laps", "0.25"});
}

TEST(SimOfflineLive, TheLogOfTheShippedSimConfigWithAnotherSeedIsTheLiveRobots) {
  expect_log_is_the_live_robot({"--config", std::string(ILM_SOURCE_DIR) + "/config/services/sim.yaml",
                                "--seed", "11", "--duration", "12"});
}

TEST(SimOfflineLive, TheLogWithEveryDetectorFailureModeIsTheLiveRobots) {
  expect_log_is_the_live_robot({"--shape", "x", "--seed", "3", "--misclassification", "0.1",
                                "--false-positives", "0.5", "--miss-rate", "0.1", "--start-x-fraction", "0.7",
                                "--laps", "0.2"});
}

TEST(SimOfflineLive, TheDetectionsDoNotDependOnTheOdometry) {
  const TempDir dir;
  const auto with = frames_of(offline_log(dir, {"--seed", "5", "--laps", "0.2"}));
  const auto noisier = frames_of(offline_log(
      dir, {"--seed", "5", "--laps", "0.2", "--odometry-noise", "0.05", "--odometry-rate", "50"}));
  const auto without = frames_of(offline_log(dir, {"--seed", "5", "--laps", "0.2", "--no-odometry"}));
  ASSERT_GT(with.size(), 50u);
  ASSERT_EQ(noisier.size(), with.size());
  ASSERT_EQ(without.size(), with.size());
  for (std::size_t i = 0; i < with.size(); ++i) {
    ASSERT_EQ(noisier[i].landmarks.size(), with[i].landmarks.size());
    ASSERT_EQ(without[i].landmarks.size(), with[i].landmarks.size());
    for (std::size_t j = 0; j < with[i].landmarks.size(); ++j) {
      EXPECT_EQ(noisier[i].landmarks[j].p_body, with[i].landmarks[j].p_body);
      EXPECT_EQ(without[i].landmarks[j].p_body, with[i].landmarks[j].p_body);
    }
  }
}

}  // namespace
}  // namespace ilm
