// Faults injected into the running simulated pipeline (real processes over loopback DDS), the
// fast part of tools/fault_matrix.sh (docs/robustness.md): the odometry source stalled, a process
// killed, a process stopped, an odometry gap while the camera goes on. After each one the fused
// pose must be back within 0.3 m of the truth within 2 s of the fault's end.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <utility>
#include <vector>

#include "fault_observer.hpp"
#include "ilm/dds/shm_segments.hpp"
#include "pipeline_processes.hpp"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;
using test::ChildProcess;
using test::FaultObserver;

constexpr double kBound = 0.3;     ///< [m] "back within 0.3 m of the truth"
constexpr double kRecovery = 2.0;  ///< [s] "within 2 s of the fault's end"

struct Pipeline {
  Pipeline(int domain, const TempDir& dir, const std::vector<std::string>& sim_args = {})
      : participant(domain, dds::default_profiles_path(), "test_faults"), observer(participant) {
    // config/deploy/sim.yaml's processes but the monitor (one test starts its own).
    for (const std::string& name : test::deployment_processes("sim")) {
      if (name == "ilm-monitor") continue;
      std::vector<std::string> argv = test::pipeline_command(name, domain, dir.path("fusion.json"));
      if (name == "ilm-sim") argv.insert(argv.end(), sim_args.begin(), sim_args.end());
      processes[name] = std::make_unique<ChildProcess>(argv);
    }
  }
  /// Waits until the robot walks (it stands 2 s on the touch line) with a settled fused pose.
  void settle() {
    ASSERT_TRUE(test::wait_until([&] { return observer.errors().size() > 100; }, 15s)) << "never localized";
    std::this_thread::sleep_for(5s);  // the scenario: the fault comes while the robot walks
    const double now = dds::now_seconds();
    const auto before = observer.errors_between(now - 2.0, now);
    ASSERT_GT(before.size(), 100u);
    ASSERT_LT(FaultObserver::max_error(before), kBound) << "not settled before the fault";
  }
  /// After a fault that ended at `end` [s, system clock]: the error is within the bound from
  /// kRecovery on (judged over 2 s more), printed with the largest error since `start`.
  void expect_recovered(const char* fault, double start, double end) {
    ASSERT_TRUE(test::wait_until([&] { return dds::now_seconds() > end + kRecovery + 2.0; }, 20s));
    const double during = FaultObserver::max_error(observer.errors_between(start, end + kRecovery));
    const auto after = observer.errors_between(end + kRecovery, end + kRecovery + 2.0);
    const double back = observer.back_within(kBound, end, end + kRecovery + 2.0);
    std::cout << fault << ": largest error " << during << " m; back within " << kBound << " m for good "
              << back << " s after the fault's end; max " << FaultObserver::max_error(after)
              << " m from 2 s after it (" << after.size() << " states)\n";
    const auto [received, localized] = observer.fused_between(end + kRecovery, end + kRecovery + 2.0);
    EXPECT_GT(after.size(), 100u) << "fusion publishes too little after the fault: " << received
                                  << " fused states received from 2 s after it, " << localized
                                  << " localized; fused_state writers matched now: "
                                  << observer.fused_writers_matched() << "; " << last_health("ilm-fusion");
    EXPECT_LT(FaultObserver::max_error(after), kBound) << fault << ": not back within 0.3 m within 2 s";
  }
  /// SIGSTOP `process` for `duration`, then SIGCONT; the fault's start and end [s, system clock].
  std::pair<double, double> stop_for(const std::string& process, std::chrono::milliseconds duration) {
    const double start = dds::now_seconds();
    processes[process]->signal(SIGSTOP);
    std::this_thread::sleep_for(duration);  // the subject: the fault held for `duration`
    processes[process]->signal(SIGCONT);
    return {start, dds::now_seconds()};
  }
  void expect_all_running() const {
    for (const auto& [name, process] : processes) EXPECT_TRUE(process->running()) << name << " died";
  }
  /// The last health sample of `process` seen, for a failure message.
  std::string last_health(const std::string& process) const {
    std::string last = "no health of " + process;
    for (const auto& h : observer.health())
      if (h.process == process) last = process + "'s last health: " + h.detail;
    return last;
  }
  /// True when a health sample of `process` in [from, to) said `state`; its detail in `detail`.
  bool health_said(const std::string& process, msg::HealthState state, double from, double to,
                   std::string& detail) const {
    for (const auto& h : observer.health())
      if (h.process == process && h.state == state && h.arrival >= from && h.arrival < to) {
        detail = h.detail;
        return true;
      }
    return false;
  }

  dds::Participant participant;
  FaultObserver observer;
  std::map<std::string, std::unique_ptr<ChildProcess>> processes;
};

// A stalled walking engine or state estimator (here the whole simulator: odometry and camera):
// fusion's state must grow uncertain for the time that passes without odometry, take the solver's
// next good fix, and say so in its health meanwhile.
TEST(Faults, OdometrySourceStoppedForTwoSecondsIsBackWithinTwoSecondsAndHealthSaysDegraded) {
  constexpr int kDomain = test::domain(0);
  const TempDir dir;
  Pipeline pipeline(kDomain, dir);
  pipeline.settle();
  const auto [start, end] = pipeline.stop_for("ilm-sim", 2s);
  pipeline.expect_recovered("odometry source stopped 2 s", start, end);
  std::string detail;
  EXPECT_TRUE(pipeline.health_said("ilm-fusion", msg::HEALTH_DEGRADED, start, end + 0.5, detail))
      << "fusion's health did not say degraded while no odometry came";
  EXPECT_NE(detail.find("odometry"), std::string::npos) << detail;
  std::cout << "fusion's health during the stall: " << detail << "\n";
  pipeline.expect_all_running();
}

// A crashed solver, started again at once (as ilm-launch's restart: on-failure does): fusion
// dead-reckons on odometry meanwhile and takes the new instance's fixes.
TEST(Faults, SolverKilledAndStartedAgainIsBackWithinTwoSeconds) {
  constexpr int kDomain = test::domain(1);
  const TempDir dir;
  Pipeline pipeline(kDomain, dir);
  pipeline.settle();
  const double start = dds::now_seconds();
  pipeline.processes["ilm-solver"]->signal(SIGKILL);
  ASSERT_TRUE(pipeline.processes["ilm-solver"]->wait_for_exit(2s));
  pipeline.processes["ilm-solver"] =
      std::make_unique<ChildProcess>(test::pipeline_command("ilm-solver", kDomain));
  const double end = dds::now_seconds();
  pipeline.expect_recovered("solver killed and started again", start, end);
  pipeline.expect_all_running();
  pipeline.processes.clear();  // the killed instance's shared memory is ours to remove
  dds::remove_orphaned_shm_segments();
}

// Fusion itself stopped for 3 s (a process starved or stopped by a debugger): on SIGCONT it finds
// odometry 3 s newer than its state, grows the covariance for the gap and takes the next fix.
TEST(Faults, FusionStoppedForThreeSecondsIsBackWithinTwoSeconds) {
  constexpr int kDomain = test::domain(2);
  const TempDir dir;
  Pipeline pipeline(kDomain, dir);
  pipeline.settle();
  const auto [start, end] = pipeline.stop_for("ilm-fusion", 3s);
  pipeline.expect_recovered("fusion stopped 3 s", start, end);
  pipeline.expect_all_running();
}

// The state estimator alone stalls for 2 s (ilm-sim --fault-signals, SIGUSR1) while the camera
// goes on: fusion fuses the fixes without odometry, and says degraded; the monitor's report
// carries the error series that shows it.
TEST(Faults, OdometryGapWhileTheCameraGoesOnIsBackWithinTwoSecondsAndHealthSaysDegraded) {
  constexpr int kDomain = test::domain(3);
  const TempDir dir;
  Pipeline pipeline(kDomain, dir, {"--fault-signals", "--fault-odometry-gap", "2"});
  // The monitor records the error series a fault run is analysed from (tools/fault_matrix.py).
  ChildProcess monitor({test::service_binary("ilm-monitor"), "--domain", std::to_string(kDomain), "--out",
                        dir.path("run"), "--no-live", "--http", ""});
  pipeline.settle();
  const double start = dds::now_seconds();
  pipeline.processes["ilm-sim"]->signal(SIGUSR1);
  std::this_thread::sleep_for(2s);  // the subject: the 2 s odometry gap (--fault-odometry-gap 2)
  const double end = dds::now_seconds();
  pipeline.expect_recovered("odometry gap 2 s", start, end);
  monitor.signal(SIGTERM);
  ASSERT_TRUE(monitor.wait_for_exit(10s)) << "the monitor did not stop";
  std::ifstream report_file(dir.path("run/report.json"));
  ASSERT_TRUE(report_file) << "no report";
  const nlohmann::json series = nlohmann::json::parse(report_file).at("error_series");
  EXPECT_DOUBLE_EQ(series.at("period_s").get<double>(), 0.1);
  const double series_start = series.at("start_s").get<double>();
  const auto& errors = series.at("max_position_error_m");
  ASSERT_GT(errors.size(), 100u);
  // The camera went on during the gap: fused states in every bin of it, and within 0.3 m from
  // 2 s after it, as the test's own observer saw.
  int in_gap = 0, after = 0;
  for (std::size_t k = 0; k < errors.size(); ++k) {
    const double t = series_start + 0.1 * static_cast<double>(k);
    if (t >= start + 0.2 && t < end - 0.2 && !errors[k].is_null()) ++in_gap;
    if (t >= end + kRecovery && t < end + kRecovery + 2.0 && !errors[k].is_null()) {
      ++after;
      EXPECT_LT(errors[k].get<double>(), kBound) << "bin at " << t - end << " s after the gap";
    }
  }
  EXPECT_GE(in_gap, 14) << "bins of the gap without a fused state";
  EXPECT_GE(after, 18);
  std::string detail;
  EXPECT_TRUE(pipeline.health_said("ilm-fusion", msg::HEALTH_DEGRADED, start, end + 0.5, detail))
      << "fusion's health did not say degraded while no odometry came";
  std::cout << "fusion's health during the gap: " << detail << "\n";
  pipeline.expect_all_running();
}

// A process stopped for longer than its peers' lease of it (config/dds/loopback.xml) is dropped
// by them; it rejoins the domain as a new participant (ilm/dds/participant.hpp) so that they take
// its samples again, on every topic, with its own state going on. A stop shorter than the lease
// changes nothing. (Without the rejoin Fast DDS 2.9 left a peer unmatched for good after such a
// stop about one time in ten: see docs/robustness.md.)
TEST(Faults, AProcessStoppedLongerThanTheLeaseRejoinsTheDomainAndAShortStopDoesNot) {
  constexpr int kDomain = test::domain(4);
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_faults");
  struct Seen {
    double arrival;  ///< [s] system clock
    double stamp;    ///< [s] the sample's
    eprosima::fastrtps::rtps::GuidPrefix_t writer;
  };
  std::mutex mutex;
  std::vector<Seen> truth, health;
  const auto recorder = [&](std::vector<Seen>& into) {
    return [&](double stamp, const dds::fdds::SampleInfo& info) {
      std::lock_guard<std::mutex> lock(mutex);
      into.push_back({dds::now_seconds(), stamp, info.sample_identity.writer_guid().guidPrefix});
    };
  };
  const auto record_truth = recorder(truth);
  const auto record_health = recorder(health);
  dds::Reader<msg::GroundTruth, msg::GroundTruthPubSubType> truth_reader(
      participant, "sim/ground_truth", [&](const msg::GroundTruth& g, const dds::fdds::SampleInfo& info) {
        record_truth(dds::to_seconds(g.stamp()), info);
      });
  dds::Reader<msg::Health, msg::HealthPubSubType> health_reader(
      participant, "health", [&](const msg::Health& h, const dds::fdds::SampleInfo& info) {
        if (h.process() == "ilm-sim") record_health(dds::to_seconds(h.stamp()), info);
      });
  ChildProcess sim(test::pipeline_command("ilm-sim", kDomain));
  const auto last = [&](const std::vector<Seen>& seen) {
    std::lock_guard<std::mutex> lock(mutex);
    return seen.empty() ? Seen{0.0, 0.0, {}} : seen.back();
  };
  const auto arrived_after = [&](const std::vector<Seen>& seen, double t) {
    std::lock_guard<std::mutex> lock(mutex);
    return std::any_of(seen.begin(), seen.end(), [&](const Seen& s) { return s.arrival > t; });
  };
  ASSERT_TRUE(test::wait_until([&] { return arrived_after(truth, 0.0) && arrived_after(health, 0.0); }, 15s))
      << "no ground truth or health from ilm-sim";
  const Seen first = last(truth);

  // Shorter than the lease: the same participant goes on.
  sim.signal(SIGSTOP);
  std::this_thread::sleep_for(500ms);  // the subject: a stop well inside the lease
  sim.signal(SIGCONT);
  const double short_end = dds::now_seconds();
  ASSERT_TRUE(test::wait_until([&] { return arrived_after(truth, short_end + 0.5); }, 2s));
  EXPECT_EQ(last(truth).writer, first.writer) << "a 0.5 s stop made the process rejoin";

  // Longer than the lease: its peers dropped it; it rejoins, and every topic comes back.
  const Seen before = last(truth);
  sim.signal(SIGSTOP);
  std::this_thread::sleep_for(3s);  // the subject: a stop past the lease
  sim.signal(SIGCONT);
  const double end = dds::now_seconds();
  EXPECT_TRUE(test::wait_until([&] { return arrived_after(truth, end + 0.2); }, 2s))
      << "no ground truth within 2 s of the end of a 3 s stop";
  EXPECT_TRUE(test::wait_until([&] { return arrived_after(health, end + 0.2); }, 3s))
      << "no health within 3 s of the end of a 3 s stop";
  const Seen after = last(truth);
  EXPECT_NE(after.writer, before.writer) << "the process did not rejoin as a new participant";
  EXPECT_NE(last(health).writer, before.writer);
  EXPECT_GT(after.stamp, before.stamp) << "the simulator's trajectory started again";
  EXPECT_TRUE(sim.running());
}

}  // namespace
}  // namespace ilm
