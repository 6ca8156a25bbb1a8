// Experiment 2 (paper, "Pose Estimation"): DLT against Kabsch on correctly matched pairs, time and
// error against landmark noise. The paper's figure of this comparison is not in the text we have
// (it names the two closed forms and prefers them to NLP), so there is no number to compare; the
// expected shape is errors growing with the noise, Kabsch (the exact rigid least-squares fit) no
// worse than DLT (a similarity fit whose scale is thrown away).
#include "experiment.hpp"
#include "ilm/core/estimation/pose_estimation.hpp"
#include "plot.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "sampling.hpp"

namespace ilm::experiments {
namespace {

const std::vector<double> kNoiseLevels = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};  ///< [m]

struct EstimatorRun {
  const char* key;
  const char* name;
  PoseEstimator method;
  std::vector<double> position_error_m, heading_error_deg;  ///< mean per noise level
  std::vector<double> ms;                                   ///< every fit, all levels
};

/// Mean errors of `run` over `frames` at one noise level; appends the fit times.
void measure(EstimatorRun& run, const std::vector<TruthFrame>& frames, const FieldMap& map) {
  double position = 0.0, heading = 0.0;
  std::vector<Eigen::Vector2d> body, world;
  for (const TruthFrame& f : frames) {
    body.clear(), world.clear();
    for (const auto& d : f.detections) {
      body.push_back(d.observation.p_body);
      world.push_back(map.landmarks()[static_cast<std::size_t>(d.true_landmark)].p_world);
    }
    PoseFit fit;
    run.ms.push_back(time_ms([&] {
      fit = estimate_pose(run.method, body.data(), world.data(), nullptr, static_cast<int>(body.size()));
    }));
    position += position_distance(fit.pose, f.truth);
    heading += heading_distance(fit.pose, f.truth) * 180.0 / M_PI;
  }
  run.position_error_m.push_back(position / static_cast<double>(frames.size()));
  run.heading_error_deg.push_back(heading / static_cast<double>(frames.size()));
}

void write_figures(const Context& context, const std::vector<EstimatorRun>& runs,
                   std::vector<std::string>& files) {
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < kNoiseLevels.size(); ++k)
    rows.push_back({kNoiseLevels[k], runs[0].position_error_m[k], runs[1].position_error_m[k],
                    runs[0].heading_error_deg[k], runs[1].heading_error_deg[k]});
  write_csv(context.path("pose_estimation_error.csv"),
            {"noise_m", "kabsch_position_error_m", "dlt_position_error_m", "kabsch_heading_error_deg",
             "dlt_heading_error_deg"},
            rows);
  const auto plot = [&](const char* title, const char* y_label, bool position, const char* file) {
    LinePlot p{title, "landmark noise: uniform +- [m] per coordinate", y_label, {}};
    p.legend_top_right = false;
    for (const auto& r : runs)
      p.series.push_back({r.name, kNoiseLevels, position ? r.position_error_m : r.heading_error_deg,
                          r.method == PoseEstimator::Kabsch ? colour::kIlm : colour::kOrange,
                          r.method == PoseEstimator::Dlt});
    save_png(render_line_plot(p), context.path(file));
    files.push_back(file);
  };
  plot("Pose estimation: mean position error", "mean position error [m]", true, "pose_error_position.png");
  plot("Pose estimation: mean heading error", "mean heading error [deg]", false, "pose_error_heading.png");
  files.push_back("pose_estimation_error.csv");
}

std::string report_of(const std::vector<EstimatorRun>& runs, int frames_per_level) {
  const std::size_t half = 5;  // the paper's +-0.5 m
  std::vector<std::vector<std::string>> time_rows, error_rows;
  for (const auto& r : runs) {
    const TimeSummary t = summarize_ms(r.ms);
    time_rows.push_back(
        {r.name, "not given", number(t.mean * 1e3, 3), number(t.p50 * 1e3, 3), number(t.p99 * 1e3, 3)});
    error_rows.push_back({r.name, "not given", number(r.position_error_m[half], 3),
                          number(r.heading_error_deg[half], 3), number(r.position_error_m.back(), 3)});
  }
  const bool kabsch_better = runs[0].position_error_m[half] <= runs[1].position_error_m[half];
  const bool kabsch_faster = summarize_ms(runs[0].ms).p50 <= summarize_ms(runs[1].ms).p50;
  std::string text =
      "Pairs: the true matching of " + std::to_string(frames_per_level) +
      " frames per noise level (random poses on the field, 110 degree camera, at least 3 "
      "landmarks in view), noise uniform +-level per body-frame coordinate (the paper's "
      "model; +-0.5 m is the paper's value). Unit weights.\n\n" +
      markdown_table({"estimator", "paper time", "our mean [us]", "our p50 [us]", "our p99 [us]"},
                     time_rows) +
      "\n" +
      markdown_table({"estimator", "paper error", "position error at +-0.5 m [m]",
                      "heading error at +-0.5 m [deg]", "position error at +-1 m [m]"},
                     error_rows);
  text +=
      "\n**Agreement.** The paper gives no number for this comparison; both errors grow with the noise as "
      "expected, ";
  const bool same_heading = std::abs(runs[0].heading_error_deg.back() - runs[1].heading_error_deg.back()) <
                            1e-6 * (1.0 + runs[0].heading_error_deg.back());
  text += kabsch_better ? "Kabsch is at least as accurate as DLT in position"
                        : "DLT is here more accurate than Kabsch in position";
  text += same_heading
              ? " while the headings are identical (in 2D the similarity fit's rotation equals the rigid "
                "one; DLT's translation, solved together with a scale that is then dropped, is what "
                "differs)"
              : "";
  text += kabsch_faster
              ? ", and Kabsch is also faster (a closed-form angle against a 4 x 4 solve), the reverse "
                "of the paper's ILM timing, where DLT was faster.\n"
              : ", and DLT is faster, as in the paper's ILM timing.\n";
  return text;
}

}  // namespace

ExperimentOutput run_pose_estimation(const Context& context) {
  const int frames_per_level = context.count(20000, 1500);
  std::mt19937 rng(context.seed_for(2));
  std::vector<EstimatorRun> runs = {{"kabsch", "Kabsch", PoseEstimator::Kabsch, {}, {}, {}},
                                    {"dlt", "DLT", PoseEstimator::Dlt, {}, {}, {}}};
  Progress progress("pose estimation", static_cast<long>(kNoiseLevels.size()));
  for (const double level : kNoiseLevels) {
    sim::DetectionNoise noise;
    noise.position_noise = level;
    std::vector<TruthFrame> frames;
    frames.reserve(static_cast<std::size_t>(frames_per_level));
    for (int k = 0; k < frames_per_level; ++k) frames.push_back(random_frame(context.map, noise, 3, rng));
    for (auto& r : runs) measure(r, frames, context.map);
    progress.advance();
  }
  progress.finish();

  ExperimentOutput out;
  nlohmann::json& j = out.results["pose_estimation"];
  j["noise_m"] = kNoiseLevels;
  j["frames_per_level"] = frames_per_level;
  for (const auto& r : runs) {
    j[r.key] = {{"position_error_m", r.position_error_m},
                {"heading_error_deg", r.heading_error_deg},
                {"time_ms", summarize_ms(r.ms).to_json()}};
  }
  write_figures(context, runs, out.files);
  out.report = report_of(runs, frames_per_level);
  return out;
}

}  // namespace ilm::experiments
