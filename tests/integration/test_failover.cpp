// Hot swap between the solvers as real processes over loopback DDS: ilm-solver
// (strength 20) and ilm-amcl (strength 10) both answer every frame; pose_estimate's EXCLUSIVE
// ownership with a 200 ms deadline lets the readers follow the strongest live one. Killed with
// SIGKILL, the ILM solver is replaced by aMCL within 250 ms and takes over again when restarted;
// `ilm-ctl primary` swaps them on purpose. fused_state keeps flowing throughout; a swap outlives ilm-ctl,
// a solver restart, and a restart of fusion and the solver together. Failover and swap work the
// same with the services composed into one ilm-node (docs/composition.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <random>
#include <set>
#include <thread>

#include "health_watch.hpp"
#include "pipeline_processes.hpp"
#include "temp_dir.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using namespace std::chrono_literals;
using test::ChildProcess;

/// The longest time fusion may take to answer an odometry sample with its fused_state, as one
/// reader of both sees it (SwapObserver::fusion_delay). Fusion publishes on every odometry sample
/// (100 Hz) and predicts through a swap, so it answers each within a few milliseconds; a fusion
/// that waited for a solver through a failover would hold them for 200 ms or more. The bound
/// leaves room for the stalls a loaded 2-core machine gives any process now and then, with or
/// without a swap: the measured figures are printed (docs/services.md). The fused_state arrival
/// gaps are printed too, but not bounded: they include the simulator's own stalls (its odometry
/// writes as late as its state).
constexpr double kMaxFusionDelay = 0.1;  // [s]

/// A solver of config/deploy/sim_failover.yaml: ilm-solver the primary (strength 20), ilm-amcl the
/// backup (strength 10).
std::vector<std::string> solver_command(const std::string& name, int domain) {
  return test::deployment_command("sim_failover", name, domain);
}

/// ilm-fusion with its checkpoint in `dir`: a restarted fusion must read the file the killed one left.
std::vector<std::string> fusion_command(int domain, const TempDir& dir) {
  return test::pipeline_command("ilm-fusion", domain, dir.path("fusion.json"));
}

/// What the readers (fusion, the monitor) see: an EXCLUSIVE pose_estimate reader of the same
/// profile, every fused_state with its arrival time, and the ground truth.
class SwapObserver {
 public:
  struct Estimate {
    double arrival;  ///< [s] system clock
    std::string solver;
  };
  struct Fused {
    double arrival;
    double written;  ///< [s] fusion's clock when it wrote the sample (source timestamp)
    std::int64_t stamp_ms;
    Pose2 pose;
    bool localized;
    std::string last_solver;
  };

  explicit SwapObserver(dds::Participant& participant)
      : truth_(participant, "sim/ground_truth",
               [this](const msg::GroundTruth& g, const dds::fdds::SampleInfo&) {
                 std::lock_guard<std::mutex> lock(mutex_);
                 truth_by_ms_[test::stamp_ms(g.stamp())] = dds::from_msg(g.pose());
               }),
        fused_(
            participant, "fused_state",
            [this](const msg::FusedState& f, const dds::fdds::SampleInfo& info) {
              const double arrival = dds::now_seconds();
              const double written = 1e-9 * static_cast<double>(info.source_timestamp.to_ns());
              std::lock_guard<std::mutex> lock(mutex_);
              fused_states_.push_back({arrival, written, test::stamp_ms(f.stamp()), dds::from_msg(f.pose()),
                                       f.localized(), f.last_solver().to_string()});
            },
            dds::keeping(test::kEveryFusedState)),
        odometry_(participant, "odometry",
                  [this](const msg::Odometry& o, const dds::fdds::SampleInfo& info) {
                    const double arrival = dds::now_seconds();
                    const double written = 1e-9 * static_cast<double>(info.source_timestamp.to_ns());
                    std::lock_guard<std::mutex> lock(mutex_);
                    odometry_samples_.push_back({arrival, written, test::stamp_ms(o.stamp())});
                  }),
        estimates_(participant, "pose_estimate",
                   [this](const msg::PoseEstimate& e, const dds::fdds::SampleInfo&) {
                     const double arrival = dds::now_seconds();
                     std::lock_guard<std::mutex> lock(mutex_);
                     estimates_seen_.push_back({arrival, e.solver().to_string()});
                   }) {}

  std::vector<Estimate> estimates() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return estimates_seen_;
  }
  std::vector<Fused> fused() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return fused_states_;
  }
  /// Arrival of the first estimate of `solver` after `t` [s]; nullopt when none came.
  std::optional<double> first_from(const std::string& solver, double t) const {
    for (const Estimate& e : estimates())
      if (e.arrival > t && e.solver == solver) return e.arrival;
    return std::nullopt;
  }
  /// True when every estimate after `t` came from `solver` (and at least one came).
  bool only_from(const std::string& solver, double t) const {
    int n = 0;
    for (const Estimate& e : estimates())
      if (e.arrival > t && ++n && e.solver != solver) return false;
    return n > 0;
  }
  /// True when an estimate of `solver` arrived in (t0, t1).
  bool any_from(const std::string& solver, double t0, double t1) const {
    for (const Estimate& e : estimates())
      if (e.arrival > t0 && e.arrival < t1 && e.solver == solver) return true;
    return false;
  }
  /// [s] the longest fused_state arrival gap after `t`, and [s] when it ended.
  std::pair<double, double> max_fused_gap_at(double t) const {
    double gap = 0.0, at = 0.0, last = -1.0;
    for (const Fused& f : fused()) {
      if (f.arrival < t) continue;
      if (last >= 0.0 && f.arrival - last > gap) {
        gap = f.arrival - last;
        at = f.arrival;
      }
      last = f.arrival;
    }
    return {gap, at};
  }
  double max_fused_gap(double t) const { return max_fused_gap_at(t).first; }
  /// [s] the longest time between two fused_state writes (source timestamps) arriving after `t`:
  /// fusion's own flow, without the delivery to this reader.
  double max_fused_write_gap(double t) const {
    double gap = 0.0, last = -1.0;
    for (const Fused& f : fused()) {
      if (f.arrival < t) continue;
      if (last >= 0.0) gap = std::max(gap, f.written - last);
      last = f.written;
    }
    return gap;
  }
  /// [s] the longest time between two odometry writes of the simulator (source timestamps)
  /// arriving after `t`: fusion publishes on each, so a late sample there is late fused_state.
  double max_odometry_write_gap(double t) const {
    std::lock_guard<std::mutex> lock(mutex_);
    double gap = 0.0, last = -1.0;
    for (const Odometry& o : odometry_samples_) {
      if (o.arrival < t) continue;
      if (last >= 0.0) gap = std::max(gap, o.written - last);
      last = o.written;
    }
    return gap;
  }
  /// What fusion made of each odometry sample that arrived here in [t0, t1]: fusion answers every
  /// one with a fused_state, stamped with the sample's stamp, or with a later one when the sample
  /// came after an estimate of a later frame (`overtaken`: a simulator that catches up after a
  /// stall of its own writes a frame before the odometry it owes, and fusion publishes its newest
  /// state). `missing` counts the samples no fused state at or after their stamp answered within
  /// kMaxFusionDelay of their arrival here, and `max_delay` [s] is the longest time from a sample's
  /// arrival here to its answer's. Unlike the arrival gaps this leaves out the simulator's own
  /// jitter (its writes are late now and then on a loaded machine, with or without a swap).
  struct FusionDelay {
    double max_delay = 0.0;
    int samples = 0;
    int overtaken = 0;
    int missing = 0;
    /// "stamp_ms+count" for each stretch of missing samples, for the failure message
    std::string missing_runs;
  };
  FusionDelay fusion_delay(double t0, double t1) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::map<std::int64_t, double> first_state_at;  // stamp -> arrival of its first fused_state
    for (const Fused& f : fused_states_) first_state_at.emplace(f.stamp_ms, f.arrival);
    // The first fused state arriving at or after `arrival` with a stamp after `stamp_ms`: its arrival.
    const auto later_answer = [&](double arrival, std::int64_t stamp_ms) -> std::optional<double> {
      const auto from = std::lower_bound(fused_states_.begin(), fused_states_.end(), arrival,
                                         [](const Fused& f, double t) { return f.arrival < t; });
      for (auto it = from; it != fused_states_.end() && it->arrival <= arrival + kMaxFusionDelay; ++it)
        if (it->stamp_ms > stamp_ms) return it->arrival;
      return std::nullopt;
    };
    FusionDelay out;
    std::int64_t run_start = -1;
    int run_length = 0;
    const auto end_run = [&] {
      if (run_length > 0)
        out.missing_runs += " " + std::to_string(run_start) + "+" + std::to_string(run_length);
      run_length = 0;
    };
    for (const Odometry& o : odometry_samples_) {
      if (o.arrival < t0 || o.arrival > t1) continue;
      ++out.samples;
      std::optional<double> answered;
      if (const auto it = first_state_at.find(o.stamp_ms); it != first_state_at.end()) {
        answered = it->second;
      } else if ((answered = later_answer(o.arrival, o.stamp_ms))) {
        ++out.overtaken;
      }
      if (!answered) {
        ++out.missing;
        if (run_length++ == 0) run_start = o.stamp_ms;
      } else {
        end_run();
        out.max_delay = std::max(out.max_delay, *answered - o.arrival);
      }
    }
    end_run();
    return out;
  }
  /// Localized fused states arriving after `t` against the ground truth at the same stamp.
  AccuracyStats accuracy(double t) const {
    std::lock_guard<std::mutex> lock(mutex_);
    AccuracyStats stats;
    for (const Fused& f : fused_states_) {
      const auto it = truth_by_ms_.find(f.stamp_ms);
      if (f.arrival >= t && f.localized && it != truth_by_ms_.end()) stats.add(f.pose, it->second);
    }
    return stats;
  }
  bool localized_by(const std::string& solver) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return !fused_states_.empty() && fused_states_.back().localized &&
           fused_states_.back().last_solver == solver;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::int64_t, Pose2> truth_by_ms_;
  std::vector<Fused> fused_states_;
  std::vector<Estimate> estimates_seen_;
  struct Odometry {
    double arrival, written;  ///< [s] here, and the simulator's clock when it wrote it
    std::int64_t stamp_ms;
  };
  std::vector<Odometry> odometry_samples_;
  // Readers last: destroyed first, so no callback runs into destroyed members.
  dds::Reader<msg::GroundTruth, msg::GroundTruthPubSubType> truth_;
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused_;
  dds::Reader<msg::Odometry, msg::OdometryPubSubType> odometry_;
  dds::Reader<msg::PoseEstimate, msg::PoseEstimatePubSubType> estimates_;
};

/// How the pipeline's services run (docs/composition.md).
enum class Form {
  kSeparate,        ///< each its own process, as sim_failover.yaml runs them
  kComposed,        ///< fusion, both solvers and perception in one ilm-node
  kComposedButIlm,  ///< fusion, aMCL and perception in one ilm-node, the ILM solver alone (to be killed)
};

/// The sim pipeline with both solvers, consumers first (as config/deploy/sim_failover.yaml): the
/// simulator starts once the others are up (their health reached `participant`). Composed, the
/// node is `fusion` (and `amcl`, `perception`, and with kComposed `ilm` too: null pointers).
struct FailoverPipeline {
  FailoverPipeline(int domain, const TempDir& dir, dds::Participant& participant,
                   Form form = Form::kSeparate) {
    const test::HealthWatch health(participant);
    if (form == Form::kSeparate) {
      fusion = std::make_unique<ChildProcess>(fusion_command(domain, dir));
      amcl = std::make_unique<ChildProcess>(solver_command("ilm-amcl", domain));
      perception = std::make_unique<ChildProcess>(test::pipeline_command("ilm-perception", domain));
    } else {
      std::set<std::string> apart{"ilm-monitor", "ilm-sim"};
      if (form == Form::kComposedButIlm) apart.insert("ilm-solver");
      fusion = std::make_unique<ChildProcess>(
          test::composed_node_command("sim_failover", domain, dir.path("fusion.json"), apart));
    }
    if (form != Form::kComposed) ilm = std::make_unique<ChildProcess>(solver_command("ilm-solver", domain));
    if (!health.wait_for({"ilm-fusion", "ilm-solver", "ilm-amcl", "ilm-perception"}, 10s))
      throw std::runtime_error("the failover pipeline's consumers did not start");
    sim = std::make_unique<ChildProcess>(test::pipeline_command("ilm-sim", domain));
  }
  std::unique_ptr<ChildProcess> fusion, ilm, amcl, perception, sim;
};

void expect_killed_ilm_solver_replaced_by_amcl(int kDomain, Form form) {
  const TempDir dir;
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_failover");
  SwapObserver observer(participant);
  FailoverPipeline pipeline(kDomain, dir, participant, form);
  ASSERT_TRUE(test::wait_until([&] { return observer.localized_by("ilm"); }, 10s)) << "ILM never localized";
  const double run_start = dds::now_seconds();
  // At a phase of the 20 Hz frames drawn from a seeded generator (printed): the switch time
  // depends on it (the readers' deadline runs from the last ILM sample; the next aMCL one follows
  // within a frame period). The 5 s are a run of ILM alone that the check below looks at.
  constexpr unsigned kPhaseSeed = 20240607u;
  std::mt19937 rng(kPhaseSeed);
  const auto phase = std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 49)(rng));
  std::printf("failover: kill at a phase of %lld ms (seed %u)\n", static_cast<long long>(phase.count()),
              kPhaseSeed);
  std::this_thread::sleep_for(5s + phase);
  ASSERT_TRUE(observer.only_from("ilm", run_start + 1.0)) << "the primary is not ILM before the kill";

  const double kill_time = dds::now_seconds();
  pipeline.ilm->signal(SIGKILL);
  ASSERT_TRUE(pipeline.ilm->wait_for_exit(2s));
  std::this_thread::sleep_for(3s);  // the subject: 3 s with the ILM solver dead
  const double restart_time = dds::now_seconds();
  pipeline.ilm = std::make_unique<ChildProcess>(solver_command("ilm-solver", kDomain));
  std::this_thread::sleep_for(5s);  // the subject: 5 s after the restart (take-over, then ILM stays)

  const std::optional<double> to_amcl = observer.first_from("amcl", kill_time);
  ASSERT_TRUE(to_amcl) << "no aMCL estimate after the kill";
  const std::optional<double> to_ilm = observer.first_from("ilm", restart_time);
  ASSERT_TRUE(to_ilm) << "the restarted ILM solver never took over";
  const auto [fused_gap, gap_end] = observer.max_fused_gap_at(kill_time - 1.0);
  // Odometry up to 0.2 s before the end: its fused_state is on its way when the test looks.
  const SwapObserver::FusionDelay delay = observer.fusion_delay(kill_time - 1.0, dds::now_seconds() - 0.2);
  const AccuracyStats accuracy = observer.accuracy(run_start);
  std::printf(
      "failover: switch to amcl %.1f ms after SIGKILL, back to ilm %.1f ms after the restart; "
      "fusion answered %d of %d odometry samples (%d with a newer state), within %.1f ms of each; longest "
      "fused_state gap "
      "%.1f ms (ending %.2f s after the kill; between fusion's writes %.1f ms, between the "
      "simulator's odometry writes %.1f ms), position RMSE %.3f m over %zu states\n",
      1e3 * (*to_amcl - kill_time), 1e3 * (*to_ilm - restart_time), delay.samples - delay.missing,
      delay.samples, delay.overtaken, 1e3 * delay.max_delay, 1e3 * fused_gap, gap_end - kill_time,
      1e3 * observer.max_fused_write_gap(kill_time - 1.0),
      1e3 * observer.max_odometry_write_gap(kill_time - 1.0), accuracy.position_rmse(), accuracy.count());
  EXPECT_LT(*to_amcl - kill_time, 0.25);
  EXPECT_FALSE(observer.any_from("ilm", *to_amcl, restart_time)) << "an ILM estimate while ILM was dead";
  EXPECT_LT(*to_ilm - restart_time, 1.0);
  EXPECT_TRUE(observer.only_from("ilm", *to_ilm + 0.5)) << "ILM did not stay primary after it came back";
  EXPECT_GT(delay.samples, 800);  // 9 s at 100 Hz
  EXPECT_EQ(delay.missing, 0) << "odometry samples fusion never published a state for (stamp ms+count):"
                              << delay.missing_runs;
  EXPECT_LT(delay.max_delay, kMaxFusionDelay);
  EXPECT_GT(accuracy.count(), 1000u);
  EXPECT_LT(accuracy.position_rmse(), 0.25);
}

TEST(Failover, KilledIlmSolverIsReplacedByAmclWithin250msAndTakesOverAgainAfterRestart) {
  expect_killed_ilm_solver_replaced_by_amcl(test::domain(0), Form::kSeparate);
}

// The same with fusion, aMCL and perception in one ilm-node: aMCL's estimates reach fusion inside
// the process, the ILM solver's from outside, and the ownership between them is the same.
TEST(Failover, ComposedFusionTakesAmclsEstimatesWithin250msOfTheIlmSolversKillAndIlmsAgainAfterRestart) {
  expect_killed_ilm_solver_replaced_by_amcl(test::domain(4), Form::kComposedButIlm);
}

/// Runs `ilm-ctl primary <solver>` on `domain`; its exit status.
int run_ctl_primary(int domain, const std::string& solver) {
  ChildProcess ctl({test::tool_binary("ilm-ctl"), "--domain", std::to_string(domain), "--readers", "3",
                    "primary", solver});
  const std::optional<int> status = ctl.wait_for_exit(10s);
  return status && WIFEXITED(*status) ? WEXITSTATUS(*status) : -1;
}

void expect_ilm_ctl_primary_swaps(int kDomain, Form form) {
  const TempDir dir;
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_failover");
  SwapObserver observer(participant);
  // When the command reached a control reader like the solvers': the swap's own latency. Each
  // command arrives twice: from ilm-ctl and from fusion, which keeps the last one (durable).
  std::mutex mutex;
  std::vector<double> commands_seen;
  std::set<std::int64_t> stamps_seen;
  dds::Reader<msg::Control, msg::ControlPubSubType> control(
      participant, "control", [&](const msg::Control& c, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        if (stamps_seen.insert(test::stamp_ms(c.stamp())).second) commands_seen.push_back(dds::now_seconds());
      });
  FailoverPipeline pipeline(kDomain, dir, participant, form);
  ASSERT_TRUE(test::wait_until([&] { return observer.localized_by("ilm"); }, 10s)) << "ILM never localized";
  const double run_start = dds::now_seconds();
  // The subject: 3 s windows, ILM primary, aMCL primary, then ILM again, each for good.
  std::this_thread::sleep_for(3s);

  const double to_amcl_sent = dds::now_seconds();
  ASSERT_EQ(run_ctl_primary(kDomain, "amcl"), 0);
  const double to_amcl_acked = dds::now_seconds();
  std::this_thread::sleep_for(3s);
  const double to_ilm_sent = dds::now_seconds();
  ASSERT_EQ(run_ctl_primary(kDomain, "ilm"), 0);
  const double to_ilm_acked = dds::now_seconds();
  std::this_thread::sleep_for(3s);

  const std::optional<double> amcl_from = observer.first_from("amcl", to_amcl_sent);
  const std::optional<double> ilm_from = observer.first_from("ilm", to_ilm_sent);
  ASSERT_TRUE(amcl_from) << "aMCL never became primary";
  ASSERT_TRUE(ilm_from) << "ILM never became primary again";
  std::vector<double> seen;
  {
    std::lock_guard<std::mutex> lock(mutex);
    seen = commands_seen;
  }
  ASSERT_EQ(seen.size(), 2u) << "the test's control reader did not get both commands";
  const SwapObserver::FusionDelay delay = observer.fusion_delay(run_start, dds::now_seconds() - 0.2);
  std::printf(
      "swap: ilm-ctl ran %.0f ms, amcl primary %.1f ms after the command arrived; ilm-ctl ran %.0f ms, "
      "ilm primary %.1f ms after it; fusion answered %d of %d odometry samples (%d with a newer state), "
      "within "
      "%.1f ms of each; "
      "longest fused_state gap %.1f ms (between fusion's writes %.1f ms, between the simulator's "
      "odometry writes %.1f ms)\n",
      1e3 * (to_amcl_acked - to_amcl_sent), 1e3 * (*amcl_from - seen[0]), 1e3 * (to_ilm_acked - to_ilm_sent),
      1e3 * (*ilm_from - seen[1]), delay.samples - delay.missing, delay.samples, delay.overtaken,
      1e3 * delay.max_delay, 1e3 * observer.max_fused_gap(run_start),
      1e3 * observer.max_fused_write_gap(run_start), 1e3 * observer.max_odometry_write_gap(run_start));
  // The switch follows the command at once (the old primary lowers its strength: ownership.hpp):
  // within a frame or two, and for good.
  EXPECT_LT(*amcl_from - seen[0], 0.25);
  EXPECT_LT(*ilm_from - seen[1], 0.25);
  EXPECT_FALSE(observer.any_from("ilm", to_amcl_acked + 0.3, to_ilm_sent))
      << "an ILM estimate while aMCL was primary";
  EXPECT_TRUE(observer.only_from("ilm", to_ilm_acked + 0.3)) << "ILM did not stay primary";
  EXPECT_TRUE(pipeline.fusion->running()) << "fusion stopped";
  EXPECT_GT(delay.samples, 700);  // 8 s at 100 Hz
  EXPECT_EQ(delay.missing, 0) << "odometry samples fusion never published a state for (stamp ms+count):"
                              << delay.missing_runs;
  EXPECT_LT(delay.max_delay, kMaxFusionDelay);
  EXPECT_LT(observer.accuracy(run_start).position_rmse(), 0.25);
}

TEST(Failover, IlmCtlPrimarySwapsTheSolversWithoutRestartingFusion) {
  expect_ilm_ctl_primary_swaps(test::domain(1), Form::kSeparate);
}

// The same with both solvers, fusion and perception in one ilm-node: the command and the solvers'
// ownership strengths work inside the process as between processes.
TEST(Failover, ComposedIlmCtlPrimarySwapsTheSolversInsideTheNode) {
  expect_ilm_ctl_primary_swaps(test::domain(5), Form::kComposed);
}

TEST(Failover, ASwapOutlivesIlmCtlAndARestartOfTheDemotedSolver) {
  // ilm-ctl's sample dies with it; fusion keeps the last swap on `control` (transient local), so
  // a restarted ILM solver starts demoted instead of taking over against the operator's choice.
  constexpr int kDomain = test::domain(2);
  const TempDir dir;
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_failover");
  SwapObserver observer(participant);
  FailoverPipeline pipeline(kDomain, dir, participant);
  ASSERT_TRUE(test::wait_until([&] { return observer.localized_by("ilm"); }, 10s)) << "ILM never localized";
  std::this_thread::sleep_for(2s);  // the scenario: 2 s of ILM primary before the swap
  ASSERT_EQ(run_ctl_primary(kDomain, "amcl"), 0);
  const double swap_acked = dds::now_seconds();
  ASSERT_TRUE(test::wait_until([&] { return observer.only_from("amcl", swap_acked + 0.3); }, 3s))
      << "aMCL did not become primary";
  pipeline.ilm->signal(SIGKILL);
  ASSERT_TRUE(pipeline.ilm->wait_for_exit(2s));
  std::this_thread::sleep_for(1s);  // the scenario: 1 s with the demoted solver dead
  const double restart_time = dds::now_seconds();
  pipeline.ilm = std::make_unique<ChildProcess>(solver_command("ilm-solver", kDomain));
  std::this_thread::sleep_for(4s);  // the subject: aMCL stays primary through 4 s after the restart
  // The restarted solver learns the kept command a moment after its writer exists (discovery,
  // then the durable sample): its first estimates may still go out at full strength, and then it
  // lowers itself (ilm/dds/ownership.hpp). From 1 s after the restart aMCL must be primary for good.
  const std::optional<double> ilm_after_restart = observer.first_from("ilm", restart_time);
  EXPECT_TRUE(observer.only_from("amcl", restart_time + 1.0))
      << "the restarted ILM solver took over although the operator made aMCL primary";
  // And the operator can still hand over to the restarted solver.
  const double back_sent = dds::now_seconds();
  ASSERT_EQ(run_ctl_primary(kDomain, "ilm"), 0);
  ASSERT_TRUE(test::wait_until([&] { return observer.first_from("ilm", back_sent).has_value(); }, 3s))
      << "the restarted ILM solver never became primary on command";
  const std::optional<double> ilm_from = observer.first_from("ilm", back_sent);
  std::printf(
      "after a swap to amcl and a restart of ilm-solver, amcl primary again for good (%s); `primary ilm` "
      "switched %.0f ms after it was sent\n",
      ilm_after_restart ? "after ILM estimates right after the restart" : "no ILM estimate at all",
      1e3 * (*ilm_from - back_sent));
}

TEST(Failover, ASwapOutlivesARestartOfFusionAndTheDemotedSolverTogether) {
  // The robot's software crashes (fusion and the ILM solver SIGKILLed) after the operator made aMCL
  // primary: the restarted fusion keeps the swap again from its checkpoint file, so the restarted
  // ILM solver demotes itself as it would with fusion alive.
  constexpr int kDomain = test::domain(3);
  const TempDir dir;
  dds::Participant participant(kDomain, dds::default_profiles_path(), "test_failover");
  SwapObserver observer(participant);
  FailoverPipeline pipeline(kDomain, dir, participant);
  ASSERT_TRUE(test::wait_until([&] { return observer.localized_by("ilm"); }, 10s)) << "ILM never localized";
  std::this_thread::sleep_for(1s);  // the scenario: 1 s of ILM primary before the swap
  ASSERT_EQ(run_ctl_primary(kDomain, "amcl"), 0);
  ASSERT_TRUE(test::wait_until([&] { return observer.localized_by("amcl"); }, 3s))
      << "fusion does not follow aMCL";
  // Fusion's checkpoint (written every 0.1 s) holding the swap: not visible on the topics, so an
  // allowance of 10 checkpoint periods.
  std::this_thread::sleep_for(1s);
  pipeline.fusion->signal(SIGKILL);
  pipeline.ilm->signal(SIGKILL);
  ASSERT_TRUE(pipeline.fusion->wait_for_exit(2s));
  ASSERT_TRUE(pipeline.ilm->wait_for_exit(2s));
  std::this_thread::sleep_for(1s);  // the scenario: 1 s with fusion and the solver dead
  const double restart_time = dds::now_seconds();
  pipeline.fusion = std::make_unique<ChildProcess>(fusion_command(kDomain, dir));
  pipeline.ilm = std::make_unique<ChildProcess>(solver_command("ilm-solver", kDomain));
  std::this_thread::sleep_for(4s);  // the subject: aMCL stays primary through 4 s after the restart
  // As in the test above: the restarted solver's first estimates may win until the kept command
  // reaches it; from 1 s after the restart aMCL must be primary for good, and fusion follows it.
  EXPECT_TRUE(observer.only_from("amcl", restart_time + 1.0))
      << "the restarted ILM solver took over although the operator made aMCL primary";
  EXPECT_TRUE(observer.localized_by("amcl")) << "the restarted fusion does not follow aMCL";
  const std::optional<double> ilm_after_restart = observer.first_from("ilm", restart_time);
  std::printf(
      "after a swap to amcl and a restart of fusion and ilm-solver together: amcl primary for good (%s)\n",
      ilm_after_restart ? "after ILM estimates right after the restart" : "no ILM estimate at all");
}

}  // namespace
}  // namespace ilm
