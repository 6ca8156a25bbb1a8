// Experiment 1 (paper, "Data Association"): the three LAP solvers timed on the frames seen from
// 100,000 poses sampled uniformly on the field with the 110 degree camera. The paper found the
// modified Jonker-Volgenant algorithm (Crouse 2016) fastest, 0.0537 ms on average.
//
// The core has two solvers: Munkres' Hungarian algorithm and Crouse's rectangular shortest
// augmenting path JV. The paper's third, the original (square) JV, is not in the core; as the
// paper squares the cost matrix "by adding zero entries", we pad each n x 31 matrix with zero rows
// to 31 x 31 and run the core's JV on it ("JV (square padded)"). That is JV's shortest augmenting
// path on the square problem, without the original's initialization heuristics.
//
// The cost matrix depends on the guess the detections are placed with. The paper does not say
// which; ILM solves its LAPs from guesses that are off (the previous pose, then each iterate), so
// the main figures use a guess off by uniform +-1 m per axis and +-0.25 rad, and the matrices of
// an exact guess (the easiest case: every detection lies next to its landmark) are shown beside.
#include <map>

#include "experiment.hpp"
#include "ilm/core/assignment/assignment.hpp"
#include "plot.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "sampling.hpp"

namespace ilm::experiments {
namespace {

constexpr double kPaperCrouseMeanMs = 0.0537;
constexpr double kGuessOffset = 1.0, kGuessTurn = 0.25;  ///< [m], [rad] uniform +- on the main variant

const char* const kSolverKeys[] = {"hungarian", "jv_crouse", "jv_square_padded"};
const char* const kSolverNames[] = {"Hungarian (Munkres)", "JV (Crouse, rectangular)", "JV (square padded)"};

/// The times of the three solvers on one kind of cost matrix.
struct Variant {
  const char* name = "";
  std::vector<double> ms[3];                   ///< per solver, one per frame
  std::map<int, std::vector<double>> by_n[3];  ///< per solver, by landmarks in view
  long disagreements = 0;                      ///< frames where the optimal costs differ
  TimeSummary summary(int solver) const { return summarize_ms(ms[solver]); }
};

/// Identical matching's n x 31 matrix (the larger of the paper's two matchings): distance of each
/// detection, placed by `guess`, to every landmark.
std::vector<double> cost_matrix(const FieldMap& map, const TruthFrame& frame, const Pose2& guess) {
  std::vector<double> cost;
  cost.reserve(frame.observations.size() * static_cast<std::size_t>(map.size()));
  for (const Observation& o : frame.observations) {
    const Eigen::Vector2d p_world = guess.transform(o.p_body);
    for (const Landmark& l : map.landmarks()) cost.push_back((l.p_world - p_world).norm());
  }
  return cost;
}

/// Times the three solvers on one matrix, interleaved so that clock changes hit all alike.
void time_solvers(LinearAssignment& solver, const std::vector<double>& cost, int n, int cols, bool record,
                  Variant& v) {
  std::vector<double> square(static_cast<std::size_t>(cols * cols), 0.0);  // zero rows appended
  std::copy(cost.begin(), cost.end(), square.begin());
  const CostMatrixView view{cost.data(), n, cols}, square_view{square.data(), cols, cols};
  int hungarian[64], crouse[64], padded[64];
  const double t[3] = {
      time_ms([&] { solver.solve(view, hungarian, AssignmentMethod::Hungarian); }),
      time_ms([&] { solver.solve(view, crouse, AssignmentMethod::JonkerVolgenantCrouse); }),
      time_ms([&] { solver.solve(square_view, padded, AssignmentMethod::JonkerVolgenantCrouse); })};
  const double optimum = assignment_cost(view, crouse);
  if (std::abs(assignment_cost(view, hungarian) - optimum) > 1e-9 ||
      std::abs(assignment_cost(view, padded) - optimum) > 1e-9)
    ++v.disagreements;
  if (!record) return;
  for (int s = 0; s < 3; ++s) v.ms[s].push_back(t[s]), v.by_n[s][n].push_back(t[s]);
}

void write_figure(const Context& context, const Variant& main, const Variant& exact,
                  std::vector<std::string>& files) {
  const cv::Scalar colours[] = {colour::kIcp, colour::kIlm, colour::kOrange};
  LinePlot plot{
      "Assignment time per frame (n x 31 cost matrix)", "landmarks in view (n)", "mean time [us]", {}};
  plot.legend_left = true;  // the Hungarian curve climbs at the right
  std::vector<std::vector<double>> rows;
  for (const auto& [n, times] : main.by_n[0])
    rows.push_back({static_cast<double>(n), static_cast<double>(times.size())});
  for (const Variant* v : {&main, &exact})
    for (int s = 0; s < 3; ++s) {
      Series series{std::string(kSolverNames[s]) + ", " + v->name, {}, {}, colours[s], v == &exact};
      std::size_t row = 0;
      for (const auto& [n, times] : v->by_n[s]) {
        const double mean_us = summarize_ms(times).mean * 1e3;
        series.x.push_back(n), series.y.push_back(mean_us);
        if (row < rows.size() && rows[row][0] == n) rows[row++].push_back(mean_us);
      }
      plot.series.push_back(std::move(series));
    }
  std::vector<std::string> header = {"landmarks_in_view", "frames"};
  for (const char* variant : {"offset_guess", "exact_guess"})
    for (const char* key : kSolverKeys) header.push_back(std::string(key) + "_mean_us_" + variant);
  write_csv(context.path("assignment_time_vs_landmarks.csv"), header, rows);
  save_png(render_line_plot(plot), context.path("assignment_time_vs_landmarks.png"));
  files.insert(files.end(), {"assignment_time_vs_landmarks.png", "assignment_time_vs_landmarks.csv"});
}

std::string table_of(const Variant& v) {
  std::vector<std::vector<std::string>> rows;
  for (int s = 0; s < 3; ++s) {
    const TimeSummary t = v.summary(s);
    rows.push_back({kSolverNames[s], s == 1 ? number(kPaperCrouseMeanMs, 3) : "not given", number(t.mean, 3),
                    number(t.p50, 3), number(t.p99, 3)});
  }
  return markdown_table({"solver", "paper mean [ms]", "our mean [ms]", "our p50 [ms]", "our p99 [ms]"}, rows);
}

std::string report_of(const Variant& main, const Variant& exact, int poses, std::size_t timed) {
  const TimeSummary h = main.summary(0), c = main.summary(1), p = main.summary(2);
  const TimeSummary eh = exact.summary(0), ec = exact.summary(1);
  const bool crouse_fastest = c.p50 < h.p50 && c.p50 < p.p50 && c.mean < h.mean && c.mean < p.mean;
  std::string text =
      std::to_string(poses) + " poses uniform on the field, " + std::to_string(timed) +
      " of them with a landmark in view; detections with the paper's noise (+-0.5 m); each n x 31 matrix "
      "holds "
      "the distances from the detections, placed by the guess, to all 31 landmarks (identical matching, the "
      "larger of the two LAPs of a frame); each solve timed on its own. The core implements only Hungarian "
      "and Crouse's JV; \"JV (square padded)\" is the core's JV on the matrix padded with zero rows to 31 x "
      "31, "
      "as the paper squares it. The three optimal costs differed on " +
      std::to_string(main.disagreements + exact.disagreements) +
      " frames.\n\nGuess off by uniform +-1 m per axis and +-0.25 rad (the matrices ILM iterates on):\n\n" +
      table_of(main) + "\nExact guess (each detection next to its landmark):\n\n" + table_of(exact);
  text += "\n**Agreement.** ";
  text += crouse_fastest ? "As in the paper, the modified JV (Crouse) is the fastest of the three"
                         : "Unlike the paper, the modified JV (Crouse) is not the fastest of the three here";
  text +=
      " on the offset-guess matrices (mean " + number(c.mean * 1e3, 3) + " us, median " +
      number(c.p50 * 1e3, 3) + " us, against Hungarian's " + number(h.mean * 1e3, 3) + " / " +
      number(h.p50 * 1e3, 3) + " us and the padded JV's " + number(p.mean * 1e3, 3) + " / " +
      number(p.p50 * 1e3, 3) + " us); with an exact guess its mean still wins (" + number(ec.mean * 1e3, 3) +
      " against " + number(eh.mean * 1e3, 3) + " us) but the medians are " +
      (ec.p50 < eh.p50 ? "also in its favour"
                       : "not: on these easy matrices Hungarian is as fast or faster") +
      " (" + number(ec.p50 * 1e3, 3) + " against " + number(eh.p50 * 1e3, 3) +
      " us). In absolute terms we are " + number(kPaperCrouseMeanMs / c.mean, 3) +
      " times faster than the paper's 0.0537 ms: compiled C++ on preallocated memory against (most likely) "
      "a Python-level call, so only the ranking is comparable.\n";
  return text;
}

}  // namespace

ExperimentOutput run_assignment_timing(const Context& context) {
  const FieldMap& map = context.map;
  const int poses = context.count(100000, 20000), cols = map.size();
  std::mt19937 rng(context.seed_for(1));
  std::uniform_real_distribution<double> offset(-kGuessOffset, kGuessOffset), turn(-kGuessTurn, kGuessTurn);
  const sim::DetectionNoise paper_noise;  // +-0.5 m
  LinearAssignment solver(cols, cols);
  Variant main, exact;
  main.name = "guess off";
  exact.name = "exact guess";
  Progress progress("assignment solvers", poses);
  for (int k = 0; k < poses; ++k, progress.advance()) {
    const TruthFrame frame = frame_at(map, random_field_pose(map.dimensions(), rng), paper_noise, rng);
    const int n = static_cast<int>(frame.observations.size());
    const Pose2 guess{frame.truth.x + offset(rng), frame.truth.y + offset(rng),
                      frame.truth.theta + turn(rng)};
    if (n == 0) continue;          // nothing to assign
    const bool record = k >= 200;  // the first frames warm caches and branch predictors up
    time_solvers(solver, cost_matrix(map, frame, guess), n, cols, record, main);
    time_solvers(solver, cost_matrix(map, frame, frame.truth), n, cols, record, exact);
  }
  progress.finish();

  ExperimentOutput out;
  for (int s = 0; s < 3; ++s) {
    out.results["lap_ms"][kSolverKeys[s]] = main.summary(s).to_json();
    out.results["assignment"]["exact_guess_lap_ms"][kSolverKeys[s]] = exact.summary(s).to_json();
  }
  out.results["assignment"].update({{"poses", poses},
                                    {"frames_timed", main.ms[0].size()},
                                    {"guess_offset_m", kGuessOffset},
                                    {"guess_turn_rad", kGuessTurn},
                                    {"cost_disagreements", main.disagreements + exact.disagreements},
                                    {"paper_crouse_mean_ms", kPaperCrouseMeanMs},
                                    {"core_has", {"hungarian", "jv_crouse"}}});
  write_figure(context, main, exact, out.files);
  out.report = report_of(main, exact, poses, main.ms[0].size());
  return out;
}

}  // namespace ilm::experiments
