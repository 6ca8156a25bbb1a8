// Experiment 6 (paper, "Simulation", Figs. sim_ILM_vs_imu and sim_statics): the robot walks the
// rectangle through the four goal-area corners; detections carry uniform +-0.5 m noise, odometry
// drifts by uniform +-0.02 m and +-0.02 rad every 10 ms. The localizer is the product's framework
// (FusedLocalizer: global localization from the start poses, ILM, outlier dropping, EKF with
// odometry); the odometry-only track integrates the same noisy odometry from the true start pose.
// The paper shows the figures without numbers; its field test reports 0.185-0.214 m and
// 3.19-4.09 deg RMSE for ILM, the nearest figures to compare with.
#include "experiment.hpp"
#include "ilm/core/evaluation/accuracy.hpp"
#include "ilm/core/fused_localizer.hpp"
#include "ilm/sim/odometry.hpp"
#include "ilm/sim/trajectory.hpp"
#include "plot.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "sampling.hpp"

namespace ilm::experiments {
namespace {

constexpr double kFrameRate = 20.0, kOdometryRate = 100.0;  ///< [Hz] as ilm-sim and the sample log
constexpr double kPaperFieldRmseLow = 0.185, kPaperFieldRmseHigh = 0.214;  ///< [m] field test, ILM
constexpr double kPaperHeadingLow = 3.189, kPaperHeadingHigh = 4.092;      ///< [deg]

struct Sample {
  double t;
  Pose2 truth, odometry;
  std::optional<Pose2> fused, ilm;  ///< fused state; the frame's own ILM pose when accepted
};

/// The paper's motion model, X += R3(theta) U dt (paper, "Filtering"), for dead reckoning.
Pose2 integrate(const Pose2& pose, const Odometry& u, double dt) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  return {pose.x + (c * u.v_forward - s * u.v_side) * dt, pose.y + (s * u.v_forward + c * u.v_side) * dt,
          wrap_angle(pose.theta + u.yaw_rate * dt)};
}

std::vector<Sample> simulate(const Context& context, double laps) {
  const sim::Trajectory trajectory = sim::Trajectory::make(sim::TrajectoryShape::Rectangle,
                                                           context.map.dimensions(), sim::TrajectoryConfig{});
  FusedLocalizer localizer(context.map, IlmConfig{}, TrackerConfig{}, FusionMode::Auto);
  std::mt19937 rng(context.seed_for(6));
  const sim::DetectionNoise paper_noise;
  const sim::OdometryNoise odometry_noise;
  const double duration = trajectory.entry_duration() + laps * trajectory.lap_duration();
  Pose2 dead_reckoning = trajectory.at(0.0).pose;
  std::vector<Sample> samples;
  long next_frame = 0, next_odometry = 0;
  Progress progress("simulation", static_cast<long>(duration * kFrameRate));
  for (;;) {
    const double t_frame = static_cast<double>(next_frame) / kFrameRate;
    const double t_odometry = static_cast<double>(next_odometry) / kOdometryRate;
    if (std::min(t_frame, t_odometry) > duration) break;
    if (t_odometry <= t_frame) {  // odometry first at equal stamps, as the logs order them
      const Odometry u =
          sim::noisy_odometry(trajectory.at(t_odometry).velocity, 1.0 / kOdometryRate, odometry_noise, rng);
      localizer.add_odometry(t_odometry, u);
      dead_reckoning = integrate(dead_reckoning, u, 1.0 / kOdometryRate);  // held until the next sample
      ++next_odometry;
      continue;
    }
    const Pose2 truth = trajectory.at(t_frame).pose;
    const TruthFrame frame = frame_at(context.map, truth, paper_noise, rng);
    const TrackUpdate& update = localizer.add_frame(t_frame, frame.observations);
    samples.push_back({t_frame, truth, dead_reckoning, localizer.fused_pose(),
                       update.accepted ? std::optional<Pose2>(update.result.pose) : std::nullopt});
    ++next_frame;
    progress.advance();
  }
  progress.finish();
  return samples;
}

struct Stats {
  AccuracyStats fused, ilm, odometry;
  long frames = 0, localized = 0;
};

Stats statistics_of(const std::vector<Sample>& samples) {
  Stats s;
  for (const Sample& x : samples) {
    ++s.frames;
    if (x.fused) s.fused.add(*x.fused, x.truth);
    if (x.ilm) s.ilm.add(*x.ilm, x.truth), ++s.localized;
    s.odometry.add(x.odometry, x.truth);
  }
  return s;
}

nlohmann::json to_json(const AccuracyStats& a) {
  return {{"frames", a.count()},
          {"position_rmse_m", a.position_rmse()},
          {"position_min_m", a.min_position()},
          {"position_max_m", a.max_position()},
          {"heading_rmse_deg", a.heading_rmse() * 180.0 / M_PI},
          {"heading_min_deg", a.min_heading() * 180.0 / M_PI},
          {"heading_max_deg", a.max_heading() * 180.0 / M_PI}};
}

void write_outputs(const Context& context, const std::vector<Sample>& samples,
                   std::vector<std::string>& files) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  FieldTrack truth{"ground truth", {}, colour::kGreen, true}, fused{"ILM + odometry (EKF)", {}, colour::kIlm},
      odometry{"odometry only", {}, colour::kBlack};
  Series fused_pos{"ILM + odometry (EKF)", {}, {}, colour::kIlm, false, false},
      odo_pos{"odometry only", {}, {}, colour::kBlack, false, false};
  Series fused_head = fused_pos, odo_head = odo_pos;
  std::vector<std::vector<double>> rows;
  for (const Sample& s : samples) {
    truth.points.emplace_back(s.truth.x, s.truth.y);
    odometry.points.emplace_back(s.odometry.x, s.odometry.y);
    if (s.fused) fused.points.emplace_back(s.fused->x, s.fused->y);
    const double fp = s.fused ? position_distance(*s.fused, s.truth) : kNan;
    const double fh = s.fused ? heading_distance(*s.fused, s.truth) * 180.0 / M_PI : kNan;
    const double op = position_distance(s.odometry, s.truth),
                 oh = heading_distance(s.odometry, s.truth) * 180.0 / M_PI;
    for (Series* x : {&fused_pos, &odo_pos, &fused_head, &odo_head}) x->x.push_back(s.t);
    fused_pos.y.push_back(fp), odo_pos.y.push_back(op), fused_head.y.push_back(fh), odo_head.y.push_back(oh);
    rows.push_back({s.t, s.truth.x, s.truth.y, s.truth.theta, s.fused ? s.fused->x : kNan,
                    s.fused ? s.fused->y : kNan, s.fused ? s.fused->theta : kNan, s.ilm ? s.ilm->x : kNan,
                    s.ilm ? s.ilm->y : kNan, s.ilm ? s.ilm->theta : kNan, s.odometry.x, s.odometry.y,
                    s.odometry.theta, fp, fh, op, oh});
  }
  write_csv(context.path("sim_trajectory.csv"),
            {"t", "truth_x", "truth_y", "truth_theta", "fused_x", "fused_y", "fused_theta", "ilm_x", "ilm_y",
             "ilm_theta", "odometry_x", "odometry_y", "odometry_theta", "fused_position_error_m",
             "fused_heading_error_deg", "odometry_position_error_m", "odometry_heading_error_deg"},
            rows);
  save_png(render_field_tracks(context.map.dimensions(), {truth, odometry, fused},
                               "Simulated rectangle through the goal-area corners"),
           context.path("sim_trajectory.png"));
  LinePlot pos{"Simulation: position error", "time [s]", "position error [m]", {fused_pos, odo_pos}};
  LinePlot head{
      "Simulation: orientation error", "time [s]", "orientation error [deg]", {fused_head, odo_head}};
  pos.legend_top_right = head.legend_top_right = true;
  pos.y_range = Range{0.0, std::max(1.0, *std::max_element(odo_pos.y.begin(), odo_pos.y.end()) * 1.05)};
  save_png(render_line_plot(pos), context.path("sim_position_error.png"));
  save_png(render_line_plot(head), context.path("sim_orientation_error.png"));
  files.insert(files.end(), {"sim_trajectory.png", "sim_position_error.png", "sim_orientation_error.png",
                             "sim_trajectory.csv"});
}

std::string report_of(const Stats& s, double laps) {
  const auto row = [](const char* name, const AccuracyStats& a, const std::string& paper_pos,
                      const std::string& paper_head) {
    return std::vector<std::string>{name,
                                    paper_pos,
                                    number(a.position_rmse(), 3),
                                    number(a.max_position(), 3),
                                    paper_head,
                                    number(a.heading_rmse() * 180.0 / M_PI, 3),
                                    number(a.max_heading() * 180.0 / M_PI, 3)};
  };
  const std::string paper_pos =
      number(kPaperFieldRmseLow, 3) + "-" + number(kPaperFieldRmseHigh, 3) + " (field test)";
  const std::string paper_head =
      number(kPaperHeadingLow, 4) + "-" + number(kPaperHeadingHigh, 4) + " (field test)";
  std::string text =
      number(laps, 2) + " lap(s) of the rectangle at 0.5 m/s after entering from the own touch line, " +
      std::to_string(s.frames) + " frames at 20 Hz (" +
      percent(static_cast<double>(s.localized) / static_cast<double>(std::max(s.frames, 1L))) +
      " accepted by the tracker), odometry at 100 Hz; global localization from the start poses "
      "(no initial pose given).\n\n" +
      markdown_table({"track", "paper position RMSE [m]", "our position RMSE [m]", "our max [m]",
                      "paper heading RMSE [deg]", "our heading RMSE [deg]", "our max [deg]"},
                     {row("ILM + odometry (EKF)", s.fused, paper_pos, paper_head),
                      row("ILM per frame (accepted frames)", s.ilm, "", ""),
                      row("odometry only", s.odometry, "drifts", "drifts")});
  const double rmse = s.fused.position_rmse();
  const std::string comparison =
      rmse < kPaperFieldRmseLow
          ? "below the paper's field-test range (a simulation has an exact map and no slipping or vibration)"
      : rmse <= kPaperFieldRmseHigh ? "within the paper's field-test range"
                                    : "above the paper's field-test range";
  text +=
      "\n**Agreement.** As in the paper's figure, the fused track follows the truth while odometry alone "
      "drifts (" +
      number(s.odometry.max_position(), 3) + " m at worst); the fused position RMSE of " + number(rmse, 3) +
      " m is " + comparison +
      "; the paper's simulation gives no number, so its field test is the reference.\n";
  return text;
}

}  // namespace

ExperimentOutput run_simulation(const Context& context) {
  const double laps = context.options.quick ? 1.0 : 3.0;
  const std::vector<Sample> samples = simulate(context, laps);
  const Stats s = statistics_of(samples);
  ExperimentOutput out;
  out.results["simulation"] = {
      {"laps", laps},
      {"frames", s.frames},
      {"accepted_frames", s.localized},
      {"fused", to_json(s.fused)},
      {"ilm_per_frame", to_json(s.ilm)},
      {"odometry_only", to_json(s.odometry)},
      {"paper_field_test_position_rmse_m", {kPaperFieldRmseLow, kPaperFieldRmseHigh}},
      {"paper_field_test_heading_rmse_deg", {kPaperHeadingLow, kPaperHeadingHigh}}};
  write_outputs(context, samples, out.files);
  out.report = report_of(s, laps);
  return out;
}

}  // namespace ilm::experiments
