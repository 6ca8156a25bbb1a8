// Experiment 4 (paper, "ILM vs ICP", Figs. ilm_max_iter and icp_max_iter): the robot stands at
// (1, 1, 0); initial guesses on a grid over the whole field with theta_0 = 0; for maximum
// iterations 1 to 8, is the final matching correct? Paper: ILM correct from 86.67 % of the field
// after 8 iterations, ILM ahead of ICP at every count; 52.78 % with a random initial orientation.
//
// Correct matching, as the paper defines it by its heat maps (matching error, dark purple =
// correct): every detection is associated with the map landmark it came from (sampling.hpp). The
// frame is noiseless, so the matching alone decides; both solvers run Algorithm 1 with the
// paper's separate-and-identical matching, outlier dropping off (it is not part of the loop).
//
// "The correct matching rate for random initial orientation for (1, 1, 0)" can be read two ways:
// the grid of initial positions with a random heading each (the heat maps' setting), or the true
// position with a random heading. Both are measured; the second on a 1 degree grid of headings.
#include "experiment.hpp"
#include "ilm/core/estimation/iterative_solver.hpp"
#include "plot.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "sampling.hpp"

namespace ilm::experiments {
namespace {

constexpr int kMaxIterations = 8;
constexpr double kPaperIlmAt8 = 0.8667, kPaperRandomOrientation = 0.5278;
const Pose2 kTruePose{1.0, 1.0, 0.0};

struct Grid {
  std::vector<double> xs, ys;  ///< cell centres [m]
  std::size_t size() const { return xs.size() * ys.size(); }
  Pose2 cell(std::size_t k, double theta) const { return {xs[k % xs.size()], ys[k / xs.size()], theta}; }
};

Grid field_grid(const FieldDimensions& field, double spacing) {
  Grid g;
  const auto steps = [&](double half) { return static_cast<int>(std::lround(2.0 * half / spacing)); };
  for (int i = 0; i <= steps(field.field_length / 2.0); ++i)
    g.xs.push_back(-field.field_length / 2.0 + i * spacing);
  for (int i = 0; i <= steps(field.field_width / 2.0); ++i)
    g.ys.push_back(-field.field_width / 2.0 + i * spacing);
  return g;
}

/// correct[k - 1][cell] for max_iterations k = 1..8.
using Sweep = std::vector<std::vector<char>>;

Sweep sweep(const Context& context, Association association, const TruthFrame& frame,
            const std::vector<Pose2>& guesses, Progress& progress, long& pose_disagreements) {
  Sweep correct(kMaxIterations);
  SolveResult result;
  for (int k = 1; k <= kMaxIterations; ++k) {
    IlmConfig config;
    config.association = association;
    config.max_iterations = k;
    config.outliers.enabled = false;
    IterativeSolver solver(context.map, config);
    for (const Pose2& guess : guesses) {
      solver.solve(frame.observations.data(), static_cast<int>(frame.observations.size()), guess, result);
      const bool matched = matching_correct(result, frame);
      // A second reading of "correct" (the pose is exact): counted to show they agree.
      const bool exact = result.ok() && position_distance(result.pose, frame.truth) < 1e-6;
      pose_disagreements += matched != exact ? 1 : 0;
      correct[static_cast<std::size_t>(k - 1)].push_back(matched ? 1 : 0);
    }
    progress.advance();
  }
  return correct;
}

std::vector<double> fractions(const Sweep& s) {
  std::vector<double> f;
  for (const auto& flags : s) f.push_back(fraction(flags));
  return f;
}

HeatMap panel(const Grid& grid, const std::vector<char>& correct, const std::string& title) {
  HeatMap h{title,
            cv::Mat(static_cast<int>(grid.ys.size()), static_cast<int>(grid.xs.size()), CV_64F),
            {grid.xs.front(), grid.xs.back()},
            {grid.ys.front(), grid.ys.back()},
            Eigen::Vector2d(kTruePose.x, kTruePose.y)};
  for (std::size_t k = 0; k < correct.size(); ++k)
    h.values.at<double>(static_cast<int>(k / grid.xs.size()), static_cast<int>(k % grid.xs.size())) =
        correct[k] ? 0.0 : 1.0;  // viridis: 0 dark purple = correct, 1 bright yellow = wrong
  return h;
}

void save_grid(const Context& context, const std::string& title, std::vector<HeatMap> panels, int columns,
               const std::string& file, std::vector<std::string>& files) {
  HeatMapGrid g{title, std::move(panels), columns, {0.0, 1.0}, "correct", "wrong"};
  save_png(render_heat_map_grid(g, context.map.dimensions()), context.path(file));
  files.push_back(file);
}

struct Results {
  Grid grid;
  std::vector<double> random_theta;
  Sweep ilm, icp, ilm_random, icp_random;
  Sweep ilm_heading, icp_heading;  ///< guesses at the true position, headings every degree
};

void write_outputs(const Context& context, const Results& r, std::vector<std::string>& files) {
  for (const auto& [sweep_of, name, file] :
       {std::tuple{&r.ilm, "ILM", "heatmap_ilm.png"}, std::tuple{&r.icp, "ICP", "heatmap_icp.png"}}) {
    std::vector<HeatMap> panels;
    for (int k = 1; k <= kMaxIterations; ++k)
      panels.push_back(panel(r.grid, (*sweep_of)[static_cast<std::size_t>(k - 1)],
                             "max iterations " + std::to_string(k) + ": " +
                                 percent(fraction((*sweep_of)[static_cast<std::size_t>(k - 1)]))));
    save_grid(context,
              std::string(name) + ": matching from guesses (x0, y0, theta0 = 0), true pose (1, 1, 0) (x)",
              std::move(panels), 4, file, files);
  }
  save_grid(context, "Random initial orientation, 8 iterations, true pose (1, 1, 0) (x)",
            {panel(r.grid, r.ilm_random.back(), "ILM: " + percent(fraction(r.ilm_random.back()))),
             panel(r.grid, r.icp_random.back(), "ICP: " + percent(fraction(r.icp_random.back())))},
            2, "heatmap_random_orientation.png", files);

  std::vector<double> ks;
  for (int k = 1; k <= kMaxIterations; ++k) ks.push_back(k);
  LinePlot plot{"Share of the field converging to the correct matching",
                "maximum iterations",
                "fraction of initial guesses correct",
                {}};
  plot.y_range = Range{0.0, 1.0};
  plot.legend_top_right = false;
  plot.series = {{"ILM, theta0 = 0", ks, fractions(r.ilm), colour::kIlm},
                 {"ICP, theta0 = 0", ks, fractions(r.icp), colour::kIcp},
                 {"ILM, random theta0", ks, fractions(r.ilm_random), colour::kIlm, true},
                 {"ICP, random theta0", ks, fractions(r.icp_random), colour::kIcp, true},
                 {"ILM, true position, random theta0", ks, fractions(r.ilm_heading),
                  colour::shade(colour::kIlm, 0.45), true},
                 {"ICP, true position, random theta0", ks, fractions(r.icp_heading),
                  colour::shade(colour::kIcp, 0.45), true},
                 {"paper ILM (86.67 %, 52.78 %)",
                  {8.0, 8.0},
                  {kPaperIlmAt8, kPaperRandomOrientation},
                  colour::kBlack,
                  false,
                  true,
                  false}};
  save_png(render_line_plot(plot), context.path("heatmap_correct_fraction.png"));
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < ks.size(); ++k)
    rows.push_back({ks[k], fractions(r.ilm)[k], fractions(r.icp)[k], fractions(r.ilm_random)[k],
                    fractions(r.icp_random)[k], fractions(r.ilm_heading)[k], fractions(r.icp_heading)[k]});
  write_csv(context.path("heatmap_correct_fraction.csv"),
            {"max_iterations", "ilm", "icp", "ilm_random_theta0", "icp_random_theta0",
             "ilm_true_position_random_theta0", "icp_true_position_random_theta0"},
            rows);
  std::vector<std::string> header = {"x0", "y0", "random_theta0"};
  for (const char* s : {"ilm", "icp", "ilm_random", "icp_random"})
    for (int k = 1; k <= kMaxIterations; ++k) header.push_back(std::string(s) + "_k" + std::to_string(k));
  std::vector<std::vector<double>> cells;
  for (std::size_t c = 0; c < r.grid.size(); ++c) {
    const Pose2 g = r.grid.cell(c, r.random_theta[c]);
    std::vector<double> row = {g.x, g.y, g.theta};
    for (const Sweep* s : {&r.ilm, &r.icp, &r.ilm_random, &r.icp_random})
      for (const auto& flags : *s) row.push_back(flags[c]);
    cells.push_back(std::move(row));
  }
  write_csv(context.path("heatmap_cells.csv"), header, cells);
  files.insert(files.end(),
               {"heatmap_correct_fraction.png", "heatmap_correct_fraction.csv", "heatmap_cells.csv"});
}

std::string report_of(const Results& r, double spacing, std::size_t landmarks, long disagreements) {
  const auto ilm = fractions(r.ilm), icp = fractions(r.icp), ilm_r = fractions(r.ilm_random),
             icp_r = fractions(r.icp_random), ilm_h = fractions(r.ilm_heading),
             icp_h = fractions(r.icp_heading);
  std::vector<std::vector<std::string>> rows;
  bool ilm_ahead = true;
  for (int k = 0; k < kMaxIterations; ++k) {
    const auto u = static_cast<std::size_t>(k);
    ilm_ahead = ilm_ahead && ilm[u] >= icp[u];
    rows.push_back({std::to_string(k + 1), k == 7 ? "86.67 %" : "", percent(ilm[u]), percent(icp[u]),
                    k == 7 ? "52.78 %" : "", percent(ilm_r[u]), percent(icp_r[u]), percent(ilm_h[u]),
                    percent(icp_h[u])});
  }
  std::string text =
      "True pose (1, 1, 0), " + std::to_string(landmarks) +
      " landmarks in view (noiseless), initial guesses on a " + number(spacing, 2) +
      " m grid over the whole field including its lines (" + std::to_string(r.grid.size()) +
      " cells). **Correct matching** (the paper's heat-map criterion, dark purple in its figures): the final "
      "association puts every detection on the map landmark that produced it; on these noiseless frames that "
      "is nearly the same as the final pose being exact: the two readings differed in " +
      std::to_string(disagreements) +
      " solves, where the iteration limit stopped on a wrong matching whose least-squares pose happens to be "
      "exact (swapped detections whose errors cancel; the mean residual stays large), which counts as wrong. "
      "Both methods use separate-and-identical matching, no outlier dropping; ICP associates "
      "nearest neighbours.\n\n" +
      markdown_table({"max iterations", "paper ILM", "our ILM", "our ICP", "paper ILM, random theta0",
                      "our ILM, grid, random theta0", "our ICP, grid, random theta0",
                      "our ILM, true position, random theta0", "our ICP, true position, random theta0"},
                     rows);
  text += "\n**Agreement.** ";
  text += ilm_ahead ? "ILM is at or above ICP at every iteration count, as in the paper; "
                    : "Unlike the paper, ICP is ahead of ILM at some iteration count; ";
  text +=
      "after 8 iterations ILM converges from " + percent(ilm[7]) +
      " of the field (paper 86.67 %). With a random initial orientation it converges from " +
      percent(ilm_r[7]) + " of the grid and from " + percent(ilm_h[7]) +
      " of the headings at the true position (paper 52.78 %, without saying which of the two it measured). "
      "The paper leaves its grid, camera range, landmark set and type handling open; ours are the "
      "product's typed 31-landmark map and the 7 m, 110 degree camera, so only the shape (ILM ahead, most of "
      "the field converging by 8 iterations at theta0 = 0) is expected to match.\n";
  return text;
}

}  // namespace

ExperimentOutput run_heat_maps(const Context& context) {
  const double spacing = context.options.quick ? 0.25 : 0.1;  // [m]
  std::mt19937 rng(context.seed_for(4));
  const TruthFrame frame = frame_at(context.map, kTruePose, noiseless(), rng);
  Results r;
  r.grid = field_grid(context.map.dimensions(), spacing);
  std::uniform_real_distribution<double> heading(-M_PI, M_PI);
  std::vector<Pose2> zero_theta, random_theta, true_position;
  for (int degree = -180; degree < 180; ++degree)
    true_position.push_back({kTruePose.x, kTruePose.y, degree * M_PI / 180.0});
  for (std::size_t c = 0; c < r.grid.size(); ++c) {
    r.random_theta.push_back(heading(rng));
    zero_theta.push_back(r.grid.cell(c, 0.0));
    random_theta.push_back(r.grid.cell(c, r.random_theta.back()));
  }
  long disagreements = 0;
  Progress progress("heat maps (ILM, ICP)", 6 * kMaxIterations);
  r.ilm = sweep(context, Association::OptimalAssignment, frame, zero_theta, progress, disagreements);
  r.icp = sweep(context, Association::NearestNeighbour, frame, zero_theta, progress, disagreements);
  r.ilm_random = sweep(context, Association::OptimalAssignment, frame, random_theta, progress, disagreements);
  r.icp_random = sweep(context, Association::NearestNeighbour, frame, random_theta, progress, disagreements);
  r.ilm_heading =
      sweep(context, Association::OptimalAssignment, frame, true_position, progress, disagreements);
  r.icp_heading =
      sweep(context, Association::NearestNeighbour, frame, true_position, progress, disagreements);
  progress.finish();

  ExperimentOutput out;
  out.results["heatmap_correct_fraction"] = {{"ilm", fractions(r.ilm)}, {"icp", fractions(r.icp)}};
  out.results["random_orientation_correct_fraction"] = {{"ilm", fractions(r.ilm_random)},
                                                        {"icp", fractions(r.icp_random)}};
  out.results["random_orientation_at_true_position_correct_fraction"] = {{"ilm", fractions(r.ilm_heading)},
                                                                         {"icp", fractions(r.icp_heading)}};
  out.results["heat_maps"] = {
      {"true_pose", {kTruePose.x, kTruePose.y, kTruePose.theta}},
      {"grid_spacing_m", spacing},
      {"cells", r.grid.size()},
      {"landmarks_in_view", frame.observations.size()},
      {"matching_vs_exact_pose_disagreements", disagreements},
      {"paper", {{"ilm_at_8", kPaperIlmAt8}, {"random_orientation", kPaperRandomOrientation}}}};
  write_outputs(context, r, out.files);
  out.report = report_of(r, spacing, frame.observations.size(), disagreements);
  return out;
}

}  // namespace ilm::experiments
