// The whole simulated pipeline as real processes started by ilm-launch from config/deploy/sim.yaml:
// ilm-sim -> ilm-perception -> ilm-solver -> ilm-fusion over loopback DDS. The fused pose must
// follow the simulator's ground truth (paper, "Simulation": ILM fused with odometry). And the same
// from pixels (config/deploy/sim_camera.yaml): ilm-sim's camera mode publishes camera_detections,
// ilm-perception projects them with the AdultSize robot file, the solver weights by the points'
// covariances. And with the robot's services composed into one ilm-node process
// (config/deploy/sim_composed.yaml): the same accuracy, and every topic still leaves the process.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <mutex>
#include <set>

#include "child_process.hpp"
#include "ilm/core/evaluation/accuracy.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;

/// What a reader outside the deployment's processes saw of its topics.
struct SeenOutside {
  unsigned long long landmarks = 0, pose_estimates = 0;
  std::set<std::string> health_processes;  ///< health.process of every sample
};

/// Runs `deployment` (config/deploy/<name>.yaml) for 25 s on `domain` and returns the fused pose's
/// error against the ground truth at the same stamps (empty on a failure, which it reports).
AccuracyStats run_deployment(const std::string& deployment, int domain, SeenOutside* seen = nullptr) {
  const TempDir dir;
  std::mutex mutex;
  std::map<std::int64_t, Pose2> truth_by_ms;  // ground truth by stamp [ms]
  std::vector<std::pair<std::int64_t, Pose2>> fused;
  dds::Participant participant(domain, dds::default_profiles_path(), "test_pipeline");
  dds::Reader<msg::GroundTruth, msg::GroundTruthPubSubType> truth(
      participant, "sim/ground_truth", [&](const msg::GroundTruth& g, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        truth_by_ms[std::llround(dds::to_seconds(g.stamp()) * 1000.0)] = dds::from_msg(g.pose());
      });
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused_reader(
      participant, "fused_state", [&](const msg::FusedState& f, const dds::fdds::SampleInfo&) {
        if (!f.localized()) return;
        std::lock_guard<std::mutex> lock(mutex);
        fused.emplace_back(std::llround(dds::to_seconds(f.stamp()) * 1000.0), dds::from_msg(f.pose()));
      });

  SeenOutside outside;
  dds::Reader<msg::Landmarks, msg::LandmarksPubSubType> landmarks(
      participant, "landmarks", [&](const msg::Landmarks&, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        ++outside.landmarks;
      });
  dds::Reader<msg::PoseEstimate, msg::PoseEstimatePubSubType> estimates(
      participant, "pose_estimate", [&](const msg::PoseEstimate&, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        ++outside.pose_estimates;
      });
  dds::Reader<msg::Health, msg::HealthPubSubType> health(
      participant, "health", [&](const msg::Health& h, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        outside.health_processes.insert(h.process().to_string());
      });

  test::ChildProcess launcher({test::tool_binary("ilm-launch"),
                               std::string(ILM_SOURCE_DIR) + "/config/deploy/" + deployment + ".yaml",
                               "--duration", "25", "--domain", std::to_string(domain), "--out",
                               dir.path("run")});
  const auto status = launcher.wait_for_exit(60s);
  AccuracyStats error;
  if (!status.has_value()) {
    ADD_FAILURE() << "ilm-launch did not end after its 25 s";
    return error;
  }
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << "a process of the pipeline died";

  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_GT(truth_by_ms.size(), 1000u) << "ground truth did not flow";
  // Fused states at 100 Hz for most of the ~20 s the robot is simulated.
  EXPECT_GT(fused.size(), 1000u) << "fused_state did not flow or never localized";
  for (const auto& [ms, pose] : fused) {
    const auto it = truth_by_ms.find(ms);  // the same 10 ms tick grid
    if (it != truth_by_ms.end()) error.add(pose, it->second);
  }
  if (seen) *seen = outside;
  std::cout << deployment << ": " << error.count() << " fused states, position RMSE " << error.position_rmse()
            << " m, heading RMSE " << error.heading_rmse() * 180.0 / M_PI << " deg\n";
  return error;
}

TEST(Pipeline, FusedPoseFollowsTheSimulatedRobot) {
  const AccuracyStats error = run_deployment("sim", test::domain(0));
  ASSERT_GT(error.count(), 500);
  EXPECT_LT(error.position_rmse(), 0.25);
  EXPECT_LT(error.heading_rmse() * 180.0 / M_PI, 5.0);
  RecordProperty("position_rmse_m", std::to_string(error.position_rmse()));
}

// From pixels: the AdultSize robot's scanning camera with its shipped sensor errors (1.5 px pixel
// noise, 0.5 deg IMU tilt error, 0.3 deg encoder errors), its rectangle, seed 1. Offline the same
// chain fuses to about 0.13 m and 1.6 deg (docs/camera.md), live 0.117 m and 1.57 deg here; the
// bound (0.2 m, 4 deg) leaves room for the live path's timing (frames lost on best-effort topics
// on a loaded machine).
TEST(Pipeline, FusedPoseFollowsTheSimulatedRobotFromPixels) {
  const AccuracyStats error = run_deployment("sim_camera", test::domain(1));
  ASSERT_GT(error.count(), 500);
  EXPECT_LT(error.position_rmse(), 0.2);
  EXPECT_LT(error.heading_rmse() * 180.0 / M_PI, 4.0);
  RecordProperty("position_rmse_m", std::to_string(error.position_rmse()));
}

// The robot's services as components of one ilm-node (docs/composition.md): fusion, the solver
// and perception hand their samples to one another inside the process, and the fused pose is as
// good as theirs apart; every topic still reaches readers in another process (this test's, with
// the topics' profiles: a QoS the node changed would not match them), and each component keeps
// its own health.
TEST(Pipeline, ComposedFusedPoseFollowsTheRobotAndEveryTopicStillLeavesTheProcess) {
  SeenOutside seen;
  const AccuracyStats error = run_deployment("sim_composed", test::domain(2), &seen);
  ASSERT_GT(error.count(), 500);
  EXPECT_LT(error.position_rmse(), 0.25);
  EXPECT_LT(error.heading_rmse() * 180.0 / M_PI, 5.0);
  // ~20 s of 20 Hz frames, each solved; a few lost to best effort on a loaded machine.
  EXPECT_GT(seen.landmarks, 300u);
  EXPECT_GT(seen.pose_estimates, 300u);
  EXPECT_THAT(seen.health_processes, ::testing::IsSupersetOf({"ilm-perception", "ilm-solver", "ilm-fusion"}));
  std::cout << "outside the node: " << seen.landmarks << " landmarks, " << seen.pose_estimates
            << " pose estimates\n";
}

}  // namespace
}  // namespace ilm
