// Experiment 7's figures, CSV and report (paper, "Field Test", Fig. "three_trajectories" and Table
// "error_statistics"): per shape the first lap of the truth, ILM and aMCL on the field (the paper
// shows only the first lap, for clarity), the position and orientation error over the whole run,
// the per-frame data; then the paper's table with ours beside it.
#include <algorithm>
#include <cstdio>
#include <opencv2/core.hpp>

#include "field_test.hpp"
#include "plot.hpp"
#include "report.hpp"

namespace ilm::experiments::field_test {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

/// `value` with a fixed number of decimals, as the paper's table prints them ("0.214", "0.0013").
std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string laps_text(double laps) {
  return number(laps, 3) + (laps == 1.0 ? " lap" : " laps");
}

double position_error(const std::optional<Pose2>& pose, const Pose2& truth) {
  return pose ? position_distance(*pose, truth) : kNan;
}
double orientation_error_deg(const std::optional<Pose2>& pose, const Pose2& truth) {
  return pose ? degrees(heading_distance(*pose, truth)) : kNan;
}

void write_trajectory_figure(const Context& context, const ShapeRun& run, const std::string& file) {
  FieldTrack truth{"ground truth", {}, colour::kGreen, true}, ilm{"ILM + odometry (EKF)", {}, colour::kIlm},
      amcl{"aMCL (200 particles)", {}, colour::kOrange};
  for (std::size_t k = 0; k < run.t.size() && run.t[k] <= run.first_lap_end_s; ++k) {
    truth.points.emplace_back(run.truth[k].x, run.truth[k].y);
    if (run.ilm.poses[k]) ilm.points.emplace_back(run.ilm.poses[k]->x, run.ilm.poses[k]->y);
    if (run.amcl.poses[k]) amcl.points.emplace_back(run.amcl.poses[k]->x, run.amcl.poses[k]->y);
  }
  const std::string title = "Field test (simulated): " + run.title + " trajectory, entry and first lap" +
                            (run.laps > 1.0 ? " of " + laps_text(run.laps) : "");
  save_png(render_field_tracks(context.map.dimensions(), {truth, ilm, amcl}, title), context.path(file));
}

/// Position error above orientation error, both over the whole run: 900 x 1200 pixels.
void write_error_figure(const Context& context, const ShapeRun& run, const std::string& file) {
  Series ilm_pos{"ILM + odometry (EKF)", {}, {}, colour::kIlm, false, false},
      amcl_pos{"aMCL (200 particles)", {}, {}, colour::kOrange, false, false};
  ilm_pos.thickness = amcl_pos.thickness = 1;
  Series ilm_head = ilm_pos, amcl_head = amcl_pos;
  for (std::size_t k = 0; k < run.t.size(); ++k) {
    for (Series* s : {&ilm_pos, &amcl_pos, &ilm_head, &amcl_head}) s->x.push_back(run.t[k]);
    ilm_pos.y.push_back(position_error(run.ilm.poses[k], run.truth[k]));
    amcl_pos.y.push_back(position_error(run.amcl.poses[k], run.truth[k]));
    ilm_head.y.push_back(orientation_error_deg(run.ilm.poses[k], run.truth[k]));
    amcl_head.y.push_back(orientation_error_deg(run.amcl.poses[k], run.truth[k]));
  }
  LinePlot pos{
      run.title + " trajectory: position error", "time [s]", "position error [m]", {ilm_pos, amcl_pos}};
  LinePlot head{run.title + " trajectory: orientation error",
                "time [s]",
                "orientation error [deg]",
                {ilm_head, amcl_head}};
  const double max_pos = std::max(run.ilm.accuracy.max_position(), run.amcl.accuracy.max_position());
  const double max_head = degrees(std::max(run.ilm.accuracy.max_heading(), run.amcl.accuracy.max_heading()));
  pos.y_range = Range{0.0, std::max(0.1, max_pos * 1.05)};
  head.y_range = Range{0.0, std::max(1.0, max_head * 1.05)};
  cv::Mat figure;
  cv::vconcat(render_line_plot(pos), render_line_plot(head), figure);
  save_png(figure, context.path(file));
}

void write_csv_of(const Context& context, const ShapeRun& run, const std::string& file) {
  const auto coordinates = [](const std::optional<Pose2>& p, std::vector<double>& row) {
    row.insert(row.end(), {p ? p->x : kNan, p ? p->y : kNan, p ? p->theta : kNan});
  };
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < run.t.size(); ++k) {
    const Pose2& truth = run.truth[k];
    std::vector<double> row{run.t[k], truth.x, truth.y, truth.theta};
    coordinates(run.ilm.poses[k], row);
    coordinates(run.amcl.poses[k], row);
    row.insert(row.end(),
               {position_error(run.ilm.poses[k], truth), orientation_error_deg(run.ilm.poses[k], truth),
                position_error(run.amcl.poses[k], truth), orientation_error_deg(run.amcl.poses[k], truth),
                static_cast<double>(run.ilm.confident[k]), static_cast<double>(run.amcl.confident[k])});
    rows.push_back(std::move(row));
  }
  write_csv(context.path(file),
            {"t", "truth_x", "truth_y", "truth_theta", "ilm_x", "ilm_y", "ilm_theta", "amcl_x", "amcl_y",
             "amcl_theta", "ilm_position_error_m", "ilm_orientation_error_deg", "amcl_position_error_m",
             "amcl_orientation_error_deg", "ilm_frame_accepted", "amcl_status_ok"},
            rows);
}

/// Rows of one of the paper's two subtables: per trajectory and method, paper beside ours.
std::string error_table(const std::vector<ShapeRun>& runs, bool position) {
  std::vector<std::vector<std::string>> rows;
  for (const ShapeRun& run : runs)
    for (const bool is_ilm : {true, false}) {
      const PaperRow& p = is_ilm ? run.paper_ilm : run.paper_amcl;
      const AccuracyStats& a = (is_ilm ? run.ilm : run.amcl).accuracy;
      const std::vector<double> paper =
          position ? std::vector<double>{p.position_rmse, p.position_min, p.position_max}
                   : std::vector<double>{p.orientation_rmse, p.orientation_min, p.orientation_max};
      const std::vector<double> ours =
          position ? std::vector<double>{a.position_rmse(), a.min_position(), a.max_position()}
                   : std::vector<double>{degrees(a.heading_rmse()), degrees(a.min_heading()),
                                         degrees(a.max_heading())};
      std::vector<std::string> row{
          run.title + " (paper: Trajectory " + std::to_string(run.paper_trajectory) + ")",
          is_ilm ? "ILM" : "aMCL"};
      // The paper's decimals: 3 for metres and degrees, 4 for the minimum orientation error.
      for (int k = 0; k < 3; ++k) {
        const int decimals = !position && k == 1 ? 4 : 3;
        row.insert(row.end(), {fixed(paper[k], decimals), fixed(ours[k], decimals)});
      }
      if (position) row.push_back(std::to_string((is_ilm ? run.ilm : run.amcl).gross_errors));
      rows.push_back(std::move(row));
    }
  const std::string unit = position ? " [m]" : " [deg]";
  const std::string what = position ? "position" : "orientation";
  std::vector<std::string> header{"trajectory",       "method",           "paper " + what + " RMSE" + unit,
                                  "our RMSE" + unit,  "paper min" + unit, "our min" + unit,
                                  "paper max" + unit, "our max" + unit};
  if (position) header.push_back("our frames > 1 m");
  return markdown_table(header, rows);
}

std::string time_table(const std::vector<ShapeRun>& runs) {
  std::vector<std::vector<std::string>> rows;
  for (const ShapeRun& run : runs)
    rows.push_back({run.title, number(run.ilm.mean_frame_ms(), 3), number(run.ilm.mean_cycle_ms(), 3),
                    number(run.amcl.mean_frame_ms(), 3), number(run.amcl.mean_cycle_ms(), 3),
                    number(kPaperAmclMs, 3)});
  return markdown_table(
      {"trajectory", "ILM frame update [ms]", "ILM with the EKF predictions [ms]",
       "aMCL measurement update [ms]", "aMCL with the motion updates [ms]", "paper aMCL [ms]"},
      rows);
}

std::string range_of(const std::vector<double>& values) {
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  return fixed(*lo, 3) + "-" + fixed(*hi, 3);
}

/// Where aMCL is not the more accurate one: what its RMSE comes from (frames far off, whether its
/// estimate still said Ok there) against ILM's far-off frames; "" when aMCL wins everywhere.
std::string where_amcl_loses(const std::vector<ShapeRun>& runs) {
  std::string text;
  for (const ShapeRun& run : runs) {
    if (run.amcl.accuracy.position_rmse() < run.ilm.accuracy.position_rmse()) continue;
    long gross_ok = 0, bursts = 0, burst = 0, longest = 0;  // bursts: runs of consecutive far-off frames
    for (std::size_t k = 0; k < run.t.size(); ++k) {
      const bool gross = position_error(run.amcl.poses[k], run.truth[k]) > kGrossError;
      gross_ok += gross && run.amcl.confident[k];
      bursts += gross && burst == 0, burst = gross ? burst + 1 : 0, longest = std::max(longest, burst);
    }
    text += std::string(text.empty() ? "; where it is not (" : "; on ") + run.title +
            "), aMCL's RMSE comes from " + std::to_string(run.amcl.gross_errors) + " frames (" +
            fixed(static_cast<double>(run.amcl.gross_errors) / kFrameRate, 1) + " s) more than 1 m off, in " +
            std::to_string(bursts) + " bursts of at most " +
            fixed(static_cast<double>(longest) / kFrameRate, 1) +
            " s in which its heaviest particle cluster jumped elsewhere on the field (" +
            std::to_string(gross_ok) + " of these frames still reported Ok), against " +
            std::to_string(run.ilm.gross_errors) + " such frames for ILM";
  }
  return text;
}

std::string agreement(const std::vector<ShapeRun>& runs) {
  std::vector<double> ilm_rmse, amcl_rmse;
  double ilm_ms = 0.0, amcl_ms = 0.0, amcl_cycle_ms = 0.0, ilm_cycle_ms = 0.0;
  int amcl_better = 0;
  for (const ShapeRun& run : runs) {
    ilm_rmse.push_back(run.ilm.accuracy.position_rmse());
    amcl_rmse.push_back(run.amcl.accuracy.position_rmse());
    amcl_better += amcl_rmse.back() < ilm_rmse.back() ? 1 : 0;
    const double n = static_cast<double>(runs.size());
    ilm_ms += run.ilm.mean_frame_ms() / n, amcl_ms += run.amcl.mean_frame_ms() / n;
    ilm_cycle_ms += run.ilm.mean_cycle_ms() / n, amcl_cycle_ms += run.amcl.mean_cycle_ms() / n;
  }
  const std::string rmse = "position RMSE " + range_of(amcl_rmse) + " m for aMCL against " +
                           range_of(ilm_rmse) + " m for ILM; paper: 0.241-0.294 m and 0.185-0.214 m";
  const std::string accuracy =
      amcl_better == 0
          ? "We agree with the paper that ILM + EKF is more accurate than aMCL on every trajectory (" + rmse +
                ")"
          : "We differ from the paper on accuracy: in this simulator aMCL is more accurate than ILM + EKF "
            "on " +
                std::to_string(amcl_better) + " of " + std::to_string(runs.size()) + " trajectories (" +
                rmse +
                "), because the simulator's detections are unbiased with a known uniform noise and its "
                "odometry "
                "noise is white, which a particle filter weighing every landmark with a matching likelihood "
                "exploits, and a real field gives neither (the paper notes trajectory-following errors and "
                "the "
                "body's periodic oscillation in bipedal walking)" +
                where_amcl_loses(runs);
  const std::string speed =
      ilm_ms < amcl_ms
          ? "we agree that ILM is faster, but by " + fixed(amcl_ms / ilm_ms, 0) + "x per frame (" +
                fixed(amcl_cycle_ms / ilm_cycle_ms, 0) +
                "x with the odometry updates) rather than the paper's ten times, because our C++ "
                "aMCL needs " +
                number(amcl_ms, 3) + " ms per frame, about " + fixed(kPaperAmclMs / amcl_ms, 0) +
                "x less than the paper's 11.4 ms"
          : "unlike the paper, ILM is not faster per frame here (" + number(ilm_ms, 3) +
                " ms against aMCL's " + number(amcl_ms, 3) + " ms)";
  return "**Agreement.** " + accuracy + "; " + speed + ".\n";
}

}  // namespace

void write_shape_outputs(const Context& context, const ShapeRun& run, std::vector<std::string>& files) {
  const std::string stem = "field_test_" + run.key;
  write_trajectory_figure(context, run, stem + "_trajectory.png");
  write_error_figure(context, run, stem + "_error.png");
  write_csv_of(context, run, stem + ".csv");
  files.insert(files.end(), {stem + "_trajectory.png", stem + "_error.png", stem + ".csv"});
}

std::string report_of(const std::vector<ShapeRun>& runs, int particles) {
  const ShapeRun& first = runs.front();
  double ilm_fix = 0.0, amcl_fix = 0.0;  // the latest first fix over the trajectories
  const auto latest = [](double so_far, double t) { return std::isnan(t) ? INFINITY : std::max(so_far, t); };
  for (const ShapeRun& run : runs)
    ilm_fix = latest(ilm_fix, run.ilm.first_fix_s), amcl_fix = latest(amcl_fix, run.amcl.first_fix_s);
  const auto fix_text = [](double t) {
    return std::isfinite(t) ? "at " + fixed(t, 2) + " s" : "never on one";
  };
  std::string text =
      laps_text(first.laps) +
      " of each trajectory at 0.5 m/s in the simulator (the paper: five laps at up to 1.0 m/s on a "
      "real field, motion-capture truth), entered from the own touch line after standing 2 s; frames at 20 "
      "Hz with the paper's detection noise (+-0.5 m), odometry at 100 Hz with its drift (+-0.02 m, "
      "+-0.02 rad per 10 ms). ILM + odometry EKF (FusedLocalizer, as ilm-localize runs it) and aMCL (" +
      std::to_string(particles) +
      " particles; each odometry sample a motion update, each frame a measurement update) get the same "
      "data and both start from the rules' start poses without an initial pose. Errors count every frame "
      "from each method's first fix on (at the latest, ILM " +
      fix_text(ilm_fix) + " and aMCL " + fix_text(amcl_fix) +
      " after the start). The paper's Trajectories 1-3 are taken to be C, X and zigzag, the order of its "
      "figure.\n\n" +
      "Position error (paper Table \"error_statistics\", a):\n\n" + error_table(runs, true) +
      "\nOrientation error (b):\n\n" + error_table(runs, false) +
      "\nMean computation time per frame. ILM's frame update is FusedLocalizer::add_frame (tracker, ILM, "
      "EKF correction), with the EKF predictions of the five odometry samples per frame added in the next "
      "column; aMCL's measurement update weighs, resamples and clusters the particles (the odometry at the "
      "frame's stamp has already moved them), and the next column adds the five motion updates per frame. "
      "The paper gives 11.4 ms for its aMCL and calls ILM about ten times faster.\n\n" +
      time_table(runs) + "\n" + agreement(runs);
  return text;
}

}  // namespace ilm::experiments::field_test
