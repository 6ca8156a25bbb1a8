// Experiment 7 (paper, "Field Test", Table "error_statistics"): ILM against aMCL with 200 particles
// on the C, X and zigzag trajectories. The paper's robot walked five laps of each on a real field
// with motion-capture truth; here the simulator (common/sim) walks them with the paper's noise
// (detections uniform +-0.5 m per coordinate, odometry uniform +-0.02 m and +-0.02 rad every
// 10 ms). Both localizers get the same frames (20 Hz) and the same odometry (100 Hz):
//   - ILM: the product's framework as ilm-localize runs it (FusedLocalizer: global localization
//     from the start poses, the tracker, outlier dropping, the odometry EKF);
//   - aMCL (common/core amcl.hpp, 200 particles): each odometry sample is a motion update, each
//     frame a measurement update with resampling and the cluster estimate (as ilm-localize
//     --solver amcl drives it), started from the rules' start poses too.
// Errors count every frame from each method's first fix on (ILM: the first fused pose; aMCL: its
// first Ok estimate), as ilm-localize reports them.
#include <algorithm>
#include <iterator>
#include <random>

#include "field_test.hpp"
#include "ilm/core/amcl/amcl.hpp"
#include "ilm/core/fused_localizer.hpp"
#include "ilm/sim/odometry.hpp"
#include "ilm/sim/trajectory.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "sampling.hpp"

namespace ilm::experiments {
namespace {

using field_test::PaperRow;
using field_test::ShapeRun;
using field_test::Track;

/// What both localizers are fed: odometry samples and frames, each in time order.
struct SimulatedData {
  std::vector<double> odometry_t;  ///< [s]
  std::vector<Odometry> odometry;
  std::vector<std::vector<Observation>> frames;  ///< one per ShapeRun::t
};

struct ShapeSpec {
  sim::TrajectoryShape shape;
  const char* key;
  const char* title;
  int paper_trajectory;
  PaperRow paper_ilm, paper_amcl;  ///< the paper's Table "error_statistics"
};

const ShapeSpec kShapes[] = {
    {sim::TrajectoryShape::C,
     "c",
     "C",
     1,
     {0.214, 0.002, 0.558, 3.189, 0.0013, 8.316},
     {0.241, 0.001, 0.713, 3.282, 0.0007, 12.127}},
    {sim::TrajectoryShape::X,
     "x",
     "X",
     2,
     {0.191, 0.002, 0.437, 4.092, 0.0007, 12.974},
     {0.294, 0.003, 0.639, 4.197, 0.0013, 14.673}},
    {sim::TrajectoryShape::Zigzag,
     "zigzag",
     "zigzag",
     3,
     {0.185, 0.003, 0.503, 3.231, 0.0003, 12.218},
     {0.253, 0.007, 0.598, 3.012, 0.0004, 16.050}},
};

/// Walks the trajectory (entry from the own touch line, standing, then `laps` laps) and records the
/// truth, the frames and the odometry.
SimulatedData simulate(const Context& context, const ShapeSpec& spec, double laps, unsigned seed,
                       ShapeRun& run) {
  const sim::Trajectory trajectory =
      sim::Trajectory::make(spec.shape, context.map.dimensions(), sim::TrajectoryConfig{});
  std::mt19937 rng(seed);
  const sim::DetectionNoise paper_noise;
  const sim::OdometryNoise odometry_noise;
  const double duration = trajectory.entry_duration() + laps * trajectory.lap_duration();
  run.first_lap_end_s = trajectory.entry_duration() + trajectory.lap_duration();
  SimulatedData data;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) / field_test::kOdometryRate;
    if (t > duration) break;
    data.odometry_t.push_back(t);
    data.odometry.push_back(
        sim::noisy_odometry(trajectory.at(t).velocity, 1.0 / field_test::kOdometryRate, odometry_noise, rng));
  }
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) / field_test::kFrameRate;
    if (t > duration) break;
    const Pose2 truth = trajectory.at(t).pose;
    run.t.push_back(t);
    run.truth.push_back(truth);
    data.frames.push_back(frame_at(context.map, truth, paper_noise, rng).observations);
  }
  return data;
}

/// Feeds the data in time order, odometry first at equal stamps (as the logs order them).
template <class OnOdometry, class OnFrame>
void replay(const SimulatedData& data, const std::vector<double>& frame_t, OnOdometry on_odometry,
            OnFrame on_frame) {
  std::size_t i = 0, k = 0;
  while (i < data.odometry_t.size() || k < frame_t.size()) {
    if (i < data.odometry_t.size() && (k == frame_t.size() || data.odometry_t[i] <= frame_t[k])) {
      on_odometry(data.odometry_t[i], data.odometry[i]);
      ++i;
    } else {
      on_frame(k++);
    }
  }
}

void record(Track& track, const std::optional<Pose2>& pose, bool confident, const Pose2& truth, double t) {
  track.poses.push_back(pose);
  track.confident.push_back(confident ? 1 : 0);
  if (!pose) return;
  if (std::isnan(track.first_fix_s)) track.first_fix_s = t;
  track.accuracy.add(*pose, truth);
  track.gross_errors += position_distance(*pose, truth) > field_test::kGrossError ? 1 : 0;
}

Track run_ilm(const Context& context, const SimulatedData& data, const ShapeRun& run, Progress& progress) {
  FusedLocalizer localizer(context.map, IlmConfig{}, TrackerConfig{}, FusionMode::Auto);
  Track track;
  replay(
      data, run.t,
      [&](double t, const Odometry& u) {
        track.odometry_ms += time_ms([&] { localizer.add_odometry(t, u); });
        ++track.odometry_samples;
      },
      [&](std::size_t k) {
        const TrackUpdate* u = nullptr;
        track.frame_ms += time_ms([&] { u = &localizer.add_frame(run.t[k], data.frames[k]); });
        record(track, localizer.fused_pose(), u->accepted, run.truth[k], run.t[k]);
        progress.advance();
      });
  return track;
}

Track run_amcl(const Context& context, const SimulatedData& data, const ShapeRun& run, unsigned seed,
               Progress& progress) {
  AmclConfig config;  // 200 particles, the paper's count
  config.seed = seed;
  Amcl amcl(context.map, config);  // starts on the rules' start poses
  Track track;
  bool converged = false;
  replay(
      data, run.t,
      [&](double t, const Odometry& u) {
        track.odometry_ms += time_ms([&] { amcl.add_odometry(t, u); });
        ++track.odometry_samples;
      },
      [&](std::size_t k) {
        // The odometry at the frame's stamp came first, so this is the measurement update alone.
        const AmclEstimate* e = nullptr;
        track.frame_ms += time_ms([&] { e = &amcl.add_frame(run.t[k], data.frames[k]); });
        converged = converged || e->status == AmclStatus::Ok;
        record(track, converged ? std::optional<Pose2>(e->pose) : std::nullopt, e->status == AmclStatus::Ok,
               run.truth[k], run.t[k]);
        progress.advance();
      });
  return track;
}

nlohmann::json to_json(const Track& track) {
  const AccuracyStats& a = track.accuracy;
  return {{"position_rmse_m", a.position_rmse()},
          {"position_min_m", a.min_position()},
          {"position_max_m", a.max_position()},
          {"orientation_rmse_deg", field_test::degrees(a.heading_rmse())},
          {"orientation_min_deg", field_test::degrees(a.min_heading())},
          {"orientation_max_deg", field_test::degrees(a.max_heading())},
          {"mean_time_ms", track.mean_frame_ms()},
          {"mean_time_with_odometry_ms", track.mean_cycle_ms()},
          {"mean_odometry_update_ms", track.mean_odometry_ms()},
          {"frames", static_cast<long>(track.poses.size())},
          {"frames_evaluated", a.count()},
          {"confident_frames", std::count(track.confident.begin(), track.confident.end(), 1)},
          {"frames_over_1m", track.gross_errors},
          {"first_fix_s", track.first_fix_s}};
}

/// The simulation's seed for shape k (its aMCL uses the next one).
unsigned shape_seed(const Context& context, unsigned k) {
  return context.seed_for(7) + 10u * k;
}

nlohmann::json paper_json(const PaperRow& p) {
  return {{"position_rmse_m", p.position_rmse},       {"position_min_m", p.position_min},
          {"position_max_m", p.position_max},         {"orientation_rmse_deg", p.orientation_rmse},
          {"orientation_min_deg", p.orientation_min}, {"orientation_max_deg", p.orientation_max}};
}

}  // namespace

ExperimentOutput run_field_test(const Context& context) {
  const double laps = context.options.quick ? 1.0 : 5.0;  // the paper: five laps of each
  std::vector<ShapeRun> runs;
  std::vector<SimulatedData> data;
  for (unsigned k = 0; k < std::size(kShapes); ++k) {
    const ShapeSpec& spec = kShapes[k];
    ShapeRun run;
    run.key = spec.key, run.title = spec.title, run.paper_trajectory = spec.paper_trajectory;
    run.paper_ilm = spec.paper_ilm, run.paper_amcl = spec.paper_amcl, run.laps = laps;
    data.push_back(simulate(context, spec, laps, shape_seed(context, k), run));
    runs.push_back(std::move(run));
  }
  long frames = 0;
  for (const ShapeRun& run : runs) frames += static_cast<long>(run.t.size());
  Progress progress("field test (ILM, aMCL)", 2 * frames);
  for (unsigned k = 0; k < runs.size(); ++k) {
    runs[k].ilm = run_ilm(context, data[k], runs[k], progress);
    runs[k].amcl = run_amcl(context, data[k], runs[k], shape_seed(context, k) + 1u, progress);
  }
  progress.finish();

  ExperimentOutput out;
  const int particles = AmclConfig{}.particles;
  nlohmann::json& meta = out.results["field_test"];
  meta = {{"laps", laps},
          {"frame_rate_hz", field_test::kFrameRate},
          {"odometry_rate_hz", field_test::kOdometryRate},
          {"amcl_particles", particles},
          {"paper_amcl_mean_time_ms", field_test::kPaperAmclMs}};
  for (const ShapeRun& run : runs) {
    out.results["trajectories"][run.key] = {{"ilm", to_json(run.ilm)}, {"amcl", to_json(run.amcl)}};
    meta["paper"][run.key] = {{"trajectory", run.paper_trajectory},
                              {"ilm", paper_json(run.paper_ilm)},
                              {"amcl", paper_json(run.paper_amcl)}};
    field_test::write_shape_outputs(context, run, out.files);
  }
  out.report = field_test::report_of(runs, particles);
  return out;
}

}  // namespace ilm::experiments
