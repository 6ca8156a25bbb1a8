// Operator commands reach fusion as well as the solvers: `ilm-ctl set-pose` moves the
// fused state to the commanded pose at once (before, fusion gated the solver's estimates from the
// new pose out as implausible and kept the old one), and `ilm-ctl relocalize` makes the fused
// state vague, so that no solver takes it as its guess and the first global fix is accepted; the
// pipeline then localizes again. Real processes over loopback DDS.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <thread>

#include "pipeline_processes.hpp"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;
using test::ChildProcess;

constexpr int kDomain = test::domain(0);

/// Every fused state (with its position variance) and the newest ground truth.
class ControlObserver {
 public:
  struct Fused {
    double arrival;  ///< [s] system clock
    Pose2 pose;
    double position_variance;  ///< covariance (0, 0) [m^2]
    bool localized;
  };
  explicit ControlObserver(dds::Participant& participant)
      : truth_(participant, "sim/ground_truth",
               [this](const msg::GroundTruth& g, const dds::fdds::SampleInfo&) {
                 std::lock_guard<std::mutex> lock(mutex_);
                 truth_pose_ = dds::from_msg(g.pose());
               }),
        fused_reader_(participant, "fused_state",
                      [this](const msg::FusedState& f, const dds::fdds::SampleInfo&) {
                        std::lock_guard<std::mutex> lock(mutex_);
                        fused_.push_back(
                            {dds::now_seconds(), dds::from_msg(f.pose()), f.covariance()[0], f.localized()});
                      }) {}

  Pose2 truth() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return truth_pose_;
  }
  std::vector<Fused> fused_since(double t) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Fused> out;
    for (const Fused& f : fused_)
      if (f.arrival >= t) out.push_back(f);
    return out;
  }
  bool localized_and_sharp() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return !fused_.empty() && fused_.back().localized && fused_.back().position_variance < 0.25;
  }

 private:
  mutable std::mutex mutex_;
  Pose2 truth_pose_;
  std::vector<Fused> fused_;
  dds::Reader<msg::GroundTruth, msg::GroundTruthPubSubType> truth_;
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused_reader_;
};

double distance(const Pose2& a, const Pose2& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

int ilm_ctl(const std::vector<std::string>& command) {
  std::vector<std::string> argv = {test::tool_binary("ilm-ctl"), "--domain", std::to_string(kDomain),
                                   "--readers", "2"};  // the solver's and fusion's control readers
  argv.insert(argv.end(), command.begin(), command.end());
  ChildProcess ctl(argv);
  const auto status = ctl.wait_for_exit(10000ms);
  return status && WIFEXITED(*status) ? WEXITSTATUS(*status) : -1;
}

TEST(Control, SetPoseMovesTheFusedStateAndRelocalizeMakesItVagueUntilLocalizedAgain) {
  TempDir dir;
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_control");
  ControlObserver observer(participant);
  // config/deploy/sim.yaml's processes in its order, but the monitor (the test observes).
  std::vector<std::unique_ptr<ChildProcess>> processes;
  for (const std::string& name : test::deployment_processes("sim", {"ilm-monitor"}))
    processes.push_back(
        std::make_unique<ChildProcess>(test::pipeline_command(name, kDomain, dir.path("fusion_state.json"))));
  ASSERT_TRUE(test::wait_until([&] { return observer.localized_and_sharp(); }, 15000ms)) << "never localized";
  // A duration of the scenario: the operator's command comes in the middle of 2 s of tracking,
  // not at the first sharp fix.
  std::this_thread::sleep_for(2s);

  // The operator says the robot is 1.5 m from where it is.
  const Pose2 truth = observer.truth();
  const Pose2 commanded{truth.x + 1.5, truth.y, truth.theta};
  const double set_at = dds::now_seconds();
  ASSERT_EQ(ilm_ctl({"set-pose", std::to_string(commanded.x), std::to_string(commanded.y),
                     std::to_string(commanded.theta)}),
            0);
  double closest = 1e9;
  const auto closest_to_commanded = [&] {
    for (const auto& f : observer.fused_since(set_at))
      closest = std::min(closest, distance(f.pose, commanded));
    return closest < 0.4;
  };
  // The robot walks at most ~0.5 m/s: 0.4 m covers the command's round trip and the 300 ms.
  EXPECT_TRUE(test::wait_until(closest_to_commanded, 300ms))
      << "the fused state did not follow the set pose: closest " << closest << " m";

  // Relocalize: vague at once, then localized again near the truth. A duration of the scenario:
  // 1 s of tracking from the set pose before the command.
  std::this_thread::sleep_for(1s);
  const double relocalize_at = dds::now_seconds();
  ASSERT_EQ(ilm_ctl({"relocalize"}), 0);
  double widest = 0.0;
  const auto vague = [&] {
    for (const auto& f : observer.fused_since(relocalize_at)) widest = std::max(widest, f.position_variance);
    return widest > 1.0;
  };
  EXPECT_TRUE(test::wait_until(vague, 300ms)) << "the fused state stayed sharp after relocalize";
  ASSERT_TRUE(test::wait_until([&] { return observer.localized_and_sharp(); }, 10000ms))
      << "not localized again after relocalize";
  const auto after = observer.fused_since(dds::now_seconds() - 0.2);
  ASSERT_FALSE(after.empty());
  EXPECT_LT(distance(after.back().pose, observer.truth()), 0.5);
  std::printf(
      "set pose: fused state %.2f m from the commanded pose within 0.3 s; relocalize: position sigma %.1f m, "
      "then %.2f m from the truth\n",
      closest, std::sqrt(widest), distance(after.back().pose, observer.truth()));
}

}  // namespace
}  // namespace ilm
