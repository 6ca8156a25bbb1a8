// Experiment 5 (paper, "ILM vs ICP", Fig. matching_rate_random_compare): the correct-matching
// rate over the whole field. True poses are sampled uniformly over the field (position and
// heading); the initial guess is off by a given distance in a random direction (heading exact), or
// by a given angle with a random sign (position exact). The paper plots the rates as surfaces,
// ILM blue above ICP red everywhere; we draw them as lines, one per maximum iteration count.
// Correct matching and solver settings as in experiment 4 (exp4_heat_maps.cpp).
#include "experiment.hpp"
#include "ilm/core/estimation/iterative_solver.hpp"
#include "plot.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "sampling.hpp"

namespace ilm::experiments {
namespace {

const std::vector<double> kPositionErrors = {0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0};  ///< [m]
const std::vector<double> kHeadingErrorsDeg = {0, 15, 30, 45, 60, 75, 90, 105, 120, 135, 150, 165, 180};
const std::vector<int> kIterationCounts = {1, 2, 4, 8};

struct Method {
  const char* key;
  const char* name;
  Association association;
  cv::Scalar colour;
};
const Method kMethods[] = {{"ilm", "ILM", Association::OptimalAssignment, colour::kIlm},
                           {"icp", "ICP", Association::NearestNeighbour, colour::kIcp}};

/// rate[method][iteration index][error index]
using Rates = std::vector<std::vector<std::vector<double>>>;

struct Solvers {
  std::vector<std::vector<IterativeSolver>> by_method;  ///< [method][iteration index]
};

Solvers make_solvers(const FieldMap& map) {
  Solvers s;
  for (const Method& m : kMethods) {
    s.by_method.emplace_back();
    for (const int k : kIterationCounts) {
      IlmConfig config;
      config.association = m.association;
      config.max_iterations = k;
      config.outliers.enabled = false;
      s.by_method.back().emplace_back(map, config);
    }
  }
  return s;
}

/// Rates over `errors`; `perturb(truth, error, rng)` makes the guess.
template <class Perturb>
Rates sweep(const Context& context, Solvers& solvers, const std::vector<double>& errors, int samples,
            Perturb perturb, std::mt19937& rng, Progress& progress) {
  Rates rates(std::size(kMethods), std::vector<std::vector<double>>(kIterationCounts.size()));
  SolveResult result;
  for (const double error : errors) {
    std::vector<std::vector<long>> hits(std::size(kMethods), std::vector<long>(kIterationCounts.size(), 0));
    for (int s = 0; s < samples; ++s) {
      // The same frame and guess for every method and count: a paired comparison.
      const TruthFrame frame = random_frame(context.map, noiseless(), 3, rng);
      const Pose2 guess = perturb(frame.truth, error, rng);
      for (std::size_t m = 0; m < std::size(kMethods); ++m)
        for (std::size_t k = 0; k < kIterationCounts.size(); ++k) {
          solvers.by_method[m][k].solve(frame.observations.data(),
                                        static_cast<int>(frame.observations.size()), guess, result);
          hits[m][k] += matching_correct(result, frame) ? 1 : 0;
        }
    }
    for (std::size_t m = 0; m < std::size(kMethods); ++m)
      for (std::size_t k = 0; k < kIterationCounts.size(); ++k)
        rates[m][k].push_back(static_cast<double>(hits[m][k]) / samples);
    progress.advance();
  }
  return rates;
}

void write_outputs(const Context& context, const Rates& rates, const std::vector<double>& errors,
                   const std::string& stem, const std::string& x_label, const std::string& title,
                   std::vector<std::string>& files) {
  LinePlot plot{title, x_label, "correct matching rate", {}};
  plot.y_range = Range{0.0, 1.0};
  std::vector<std::string> header = {"error"};
  for (std::size_t m = 0; m < std::size(kMethods); ++m)
    for (std::size_t k = 0; k < kIterationCounts.size(); ++k) {
      const double strength =
          0.35 + 0.65 * static_cast<double>(k + 1) / static_cast<double>(kIterationCounts.size());
      plot.series.push_back(
          {std::string(kMethods[m].name) + ", " + std::to_string(kIterationCounts[k]) + " it.", errors,
           rates[m][k], colour::shade(kMethods[m].colour, strength), m == 1});
      header.push_back(std::string(kMethods[m].key) + "_k" + std::to_string(kIterationCounts[k]));
    }
  std::vector<std::vector<double>> rows;
  for (std::size_t e = 0; e < errors.size(); ++e) {
    std::vector<double> row = {errors[e]};
    for (const auto& by_k : rates)
      for (const auto& r : by_k) row.push_back(r[e]);
    rows.push_back(std::move(row));
  }
  write_csv(context.path(stem + ".csv"), header, rows);
  save_png(render_line_plot(plot), context.path(stem + ".png"));
  files.insert(files.end(), {stem + ".png", stem + ".csv"});
}

nlohmann::json to_json(const Rates& rates, const std::vector<double>& errors, const char* unit) {
  nlohmann::json j = {{std::string("error_") + unit, errors}, {"max_iterations", kIterationCounts}};
  for (std::size_t m = 0; m < std::size(kMethods); ++m) j[kMethods[m].key] = rates[m];
  return j;
}

/// Cells (error, count) where ILM is below ICP, as text ("" when none); with `significant`, only
/// those where the gap exceeds two standard errors of the difference of the two rates.
std::string ilm_below_icp(const Rates& r, const std::vector<double>& errors, const char* unit, int samples,
                          bool significant) {
  std::string cells;
  for (std::size_t k = 0; k < kIterationCounts.size(); ++k)
    for (std::size_t e = 0; e < errors.size(); ++e) {
      const double ilm = r[0][k][e], icp = r[1][k][e];
      const double se = std::sqrt((ilm * (1.0 - ilm) + icp * (1.0 - icp)) / samples);
      if (ilm < icp && (!significant || icp - ilm > 2.0 * se))
        cells += (cells.empty() ? "" : ", ") + number(errors[e], 3) + " " + unit + " at " +
                 std::to_string(kIterationCounts[k]) + " it. (" + percent(ilm) + " vs " + percent(icp) + ")";
    }
  return cells;
}

std::string report_of(const Rates& pos, const Rates& head, int samples) {
  const auto table = [](const Rates& r, const std::vector<double>& errors, const char* unit) {
    std::vector<std::vector<std::string>> rows;
    for (std::size_t e = 0; e < errors.size(); e += 2)
      rows.push_back({number(errors[e], 3) + " " + unit, percent(r[0][1][e]), percent(r[1][1][e]),
                      percent(r[0][3][e]), percent(r[1][3][e])});
    return markdown_table({"initial error", "ILM, 2 it.", "ICP, 2 it.", "ILM, 8 it.", "ICP, 8 it."}, rows);
  };
  const auto join = [](const std::string& a, const std::string& b) {
    return a.empty() || b.empty() ? a + b : a + ", " + b;
  };
  const std::string below = join(ilm_below_icp(pos, kPositionErrors, "m", samples, false),
                                 ilm_below_icp(head, kHeadingErrorsDeg, "deg", samples, false));
  const std::string significant = join(ilm_below_icp(pos, kPositionErrors, "m", samples, true),
                                       ilm_below_icp(head, kHeadingErrorsDeg, "deg", samples, true));
  std::string text = std::to_string(samples) +
                     " true poses per error value, uniform over the field, at least 3 landmarks in view, "
                     "noiseless; position errors in a random direction with the true heading, heading errors "
                     "with a random sign at the true position. The paper gives these only as surfaces "
                     "(no numbers).\n\nInitial position error:\n\n" +
                     table(pos, kPositionErrors, "m") + "\nInitial orientation error:\n\n" +
                     table(head, kHeadingErrorsDeg, "deg");
  text += "\n**Agreement.** ";
  if (below.empty())
    text += "As in the paper, ILM is at or above ICP at every error and iteration count.\n";
  else if (significant.empty())
    text +=
        "ILM is at or above ICP everywhere except at " + below +
        ", each gap within two standard errors of the sampling (so not a measured reversal); otherwise as "
        "in the paper.\n";
  else
    text += "Unlike the paper's surfaces, ILM is below ICP by more than two standard errors at " +
            significant + " (all cells below: " + below + "); elsewhere ILM is at or above ICP.\n";
  return text;
}

}  // namespace

ExperimentOutput run_field_matching_rates(const Context& context) {
  const int samples = context.count(5000, 300);
  std::mt19937 rng(context.seed_for(5));
  Solvers solvers = make_solvers(context.map);
  std::uniform_real_distribution<double> direction(-M_PI, M_PI);
  std::bernoulli_distribution sign(0.5);
  Progress progress("field matching rates",
                    static_cast<long>(kPositionErrors.size() + kHeadingErrorsDeg.size()));
  const Rates pos = sweep(
      context, solvers, kPositionErrors, samples,
      [&](const Pose2& t, double d, std::mt19937& g) {
        const double a = direction(g);
        return Pose2{t.x + d * std::cos(a), t.y + d * std::sin(a), t.theta};
      },
      rng, progress);
  const Rates head = sweep(
      context, solvers, kHeadingErrorsDeg, samples,
      [&](const Pose2& t, double deg, std::mt19937& g) {
        return Pose2{t.x, t.y, wrap_angle(t.theta + (sign(g) ? 1.0 : -1.0) * deg * M_PI / 180.0)};
      },
      rng, progress);
  progress.finish();

  ExperimentOutput out;
  out.results["field_matching_rate"] = {{"samples_per_error", samples},
                                        {"position", to_json(pos, kPositionErrors, "m")},
                                        {"orientation", to_json(head, kHeadingErrorsDeg, "deg")}};
  write_outputs(context, pos, kPositionErrors, "matching_rate_vs_position_error",
                "initial position error [m]",
                "Correct matching vs initial position error (ILM solid, ICP dashed)", out.files);
  write_outputs(context, head, kHeadingErrorsDeg, "matching_rate_vs_orientation_error",
                "initial orientation error [deg]",
                "Correct matching vs initial orientation error (ILM solid, ICP dashed)", out.files);
  out.report = report_of(pos, head, samples);
  return out;
}

}  // namespace ilm::experiments
