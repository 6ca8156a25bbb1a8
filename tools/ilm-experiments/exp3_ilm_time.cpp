// Experiment 3 (paper, "Iterative Landmark Matching"): the time of one ILM frame with at most 4
// iterations, with DLT and with Kabsch. Paper: 0.901 ms (DLT) and 1.132 ms (Kabsch) on average.
// Frames as in tools/benchmarks/bench_localization.cpp: random poses, the paper's +-0.5 m noise,
// the guess 0.5 m off the truth in a random direction (a tracking frame), the product's solver
// configuration otherwise (separate and identical matching, outlier dropping on).
#include "experiment.hpp"
#include "ilm/core/estimation/iterative_solver.hpp"
#include "ilm/core/evaluation/run_statistics.hpp"
#include "plot.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "sampling.hpp"

namespace ilm::experiments {
namespace {

constexpr double kPaperDlt = 0.901, kPaperKabsch = 1.132;  ///< [ms]

struct EstimatorRun {
  const char* key;
  const char* name;
  PoseEstimator method;
  double paper_ms;
  std::vector<double> ms;
  long ok = 0;
  double sum_sq_position = 0.0;
};

IlmConfig config_for(PoseEstimator method) {
  IlmConfig config;
  config.max_iterations = 4;
  config.estimator = method;
  return config;
}

void write_figure(const Context& context, const std::vector<EstimatorRun>& runs,
                  std::vector<std::string>& files) {
  std::vector<std::vector<double>> rows;
  LinePlot plot{"ILM time per frame (<= 4 iterations): distribution",
                "time per frame [us]",
                "fraction of frames at or below",
                {}};
  plot.y_range = Range{0.0, 1.0};
  plot.legend_top_right = false;
  std::vector<double> quantiles;
  for (int q = 0; q <= 100; ++q) quantiles.push_back(q / 100.0);
  std::vector<std::vector<double>> us(runs.size());
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (const double q : quantiles) us[r].push_back(percentile(runs[r].ms, q) * 1e3);
  for (std::size_t k = 0; k < quantiles.size(); ++k) rows.push_back({quantiles[k], us[0][k], us[1][k]});
  for (std::size_t r = 0; r < runs.size(); ++r)
    plot.series.push_back({runs[r].name, us[r], quantiles,
                           runs[r].method == PoseEstimator::Kabsch ? colour::kIlm : colour::kOrange,
                           runs[r].method == PoseEstimator::Dlt, false});
  // The last percent is a long tail (RANSAC frames); the figure shows the body up to p99.
  plot.x_range = Range{0.0, std::max(us[0][99], us[1][99]) * 1.1};
  write_csv(context.path("ilm_frame_time_quantiles.csv"), {"quantile", "kabsch_us", "dlt_us"}, rows);
  save_png(render_line_plot(plot), context.path("ilm_frame_time_cdf.png"));
  files.insert(files.end(), {"ilm_frame_time_cdf.png", "ilm_frame_time_quantiles.csv"});
}

std::string report_of(const std::vector<EstimatorRun>& runs, int frames) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : runs) {
    const TimeSummary t = summarize_ms(r.ms);
    rows.push_back({r.name, number(r.paper_ms, 4), number(t.mean, 3), number(t.p50, 3), number(t.p99, 3),
                    percent(static_cast<double>(r.ok) / frames),
                    number(std::sqrt(r.sum_sq_position / static_cast<double>(std::max(r.ok, 1L))), 3)});
  }
  const TimeSummary kabsch = summarize_ms(runs[0].ms), dlt = summarize_ms(runs[1].ms);
  std::string text = std::to_string(frames) +
                     " frames: random poses on the field with at least 3 landmarks in view, paper noise "
                     "(+-0.5 m), guess 0.5 m off in a random direction, at most 4 iterations, separate and "
                     "identical matching, outlier dropping on.\n\n" +
                     markdown_table({"estimator", "paper mean [ms]", "our mean [ms]", "our p50 [ms]",
                                     "our p99 [ms]", "frames ok", "position RMSE of ok frames [m]"},
                                    rows);
  text += "\n**Agreement.** One ILM frame takes " + number(kabsch.mean * 1e3, 3) + " us (Kabsch) and " +
          number(dlt.mean * 1e3, 3) + " us (DLT) on average, about " + number(kPaperKabsch / kabsch.mean, 3) +
          " and " + number(kPaperDlt / dlt.mean, 3) +
          " times faster than the paper (C++ against the paper's implementation, most likely Python); ";
  const bool dlt_mean_faster = dlt.mean < kabsch.mean, dlt_median_faster = dlt.p50 < kabsch.p50;
  if (dlt_mean_faster && dlt_median_faster)
    text += "DLT is faster than Kabsch in mean and median, as in the paper.\n";
  else if (!dlt_mean_faster && !dlt_median_faster)
    text +=
        "the order differs from the paper: Kabsch (a closed-form angle) is faster than DLT (a 4 x 4 solve) "
        "in "
        "mean and median, while the paper's DLT was faster (it does not say how its Kabsch was computed).\n";
  else if (dlt_median_faster)
    text +=
        "the order is mixed: DLT is faster at the median, Kabsch in the mean; DLT's tail is longer, probably "
        "because its biased translation fails the error test more often (" +
        percent(1.0 - static_cast<double>(runs[1].ok) / frames) +
        " of its frames) and such frames run outlier dropping. The paper reports DLT faster on average.\n";
  else
    text +=
        "the order is mixed: DLT is faster in the mean, Kabsch at the median; the paper reports DLT faster "
        "on "
        "average.\n";
  return text;
}

}  // namespace

ExperimentOutput run_ilm_frame_time(const Context& context) {
  const int frames = context.count(20000, 2000);
  std::mt19937 rng(context.seed_for(3));
  std::uniform_real_distribution<double> direction(-M_PI, M_PI);
  const sim::DetectionNoise paper_noise;
  std::vector<EstimatorRun> runs = {{"kabsch", "Kabsch", PoseEstimator::Kabsch, kPaperKabsch, {}},
                                    {"dlt", "DLT", PoseEstimator::Dlt, kPaperDlt, {}}};
  std::vector<IterativeSolver> solvers;
  for (const auto& r : runs) solvers.emplace_back(context.map, config_for(r.method));
  SolveResult result;
  result.matches.reserve(64);
  Progress progress("ILM frame time", frames);
  for (int k = 0; k < frames; ++k, progress.advance()) {
    const TruthFrame frame = random_frame(context.map, paper_noise, 3, rng);
    const double a = direction(rng);
    const Pose2 guess{frame.truth.x + 0.5 * std::cos(a), frame.truth.y + 0.5 * std::sin(a),
                      frame.truth.theta};
    for (std::size_t s = 0; s < runs.size(); ++s) {  // interleaved: both see the same clock conditions
      const auto count = static_cast<int>(frame.observations.size());
      runs[s].ms.push_back(
          time_ms([&] { solvers[s].solve(frame.observations.data(), count, guess, result); }));
      if (!result.ok()) continue;
      ++runs[s].ok;
      runs[s].sum_sq_position += std::pow(position_distance(result.pose, frame.truth), 2);
    }
  }
  progress.finish();

  ExperimentOutput out;
  for (const auto& r : runs) {
    out.results["ilm_frame_ms"][r.key] = summarize_ms(r.ms).to_json();
    out.results["ilm_frame"][r.key] = {
        {"paper_mean_ms", r.paper_ms},
        {"ok_fraction", static_cast<double>(r.ok) / frames},
        {"position_rmse_m", std::sqrt(r.sum_sq_position / static_cast<double>(std::max(r.ok, 1L)))}};
  }
  out.results["ilm_frame"]["frames"] = frames;
  write_figure(context, runs, out.files);
  out.report = report_of(runs, frames);
  return out;
}

}  // namespace ilm::experiments
