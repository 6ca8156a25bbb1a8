#pragma once
// Experiment 7 (paper, "Field Test"), shared between its simulation (exp7_field_test.cpp) and its
// figures, CSV and report (exp7_field_test_output.cpp): ILM + odometry EKF and aMCL run on the same
// simulated frames and odometry of the C, X and zigzag trajectories.

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "experiment.hpp"
#include "ilm/core/evaluation/accuracy.hpp"
#include "ilm/core/model/pose2.hpp"

namespace ilm::experiments::field_test {

inline constexpr double kFrameRate = 20.0;      ///< [Hz] detection frames, as ilm-sim and the sample log
inline constexpr double kOdometryRate = 100.0;  ///< [Hz] odometry, the paper's 10 ms
inline constexpr double kPaperAmclMs = 11.4;    ///< [ms] the paper's aMCL time per frame (0.0114 s)
inline constexpr double kGrossError = 1.0;      ///< [m] a position error beyond this: the robot is lost

/// One localizer's run over a shape: its pose per frame and its cost.
struct Track {
  std::vector<std::optional<Pose2>> poses;  ///< one per frame; nullopt before its first fix
  /// One per frame: ILM's tracker accepted the frame; aMCL's estimate was Ok (one dominant cluster).
  std::vector<char> confident;
  long gross_errors = 0;     ///< frames whose position error exceeds kGrossError
  AccuracyStats accuracy;    ///< over the frames from its first fix on
  double frame_ms = 0.0;     ///< [ms] total wall time of the frame updates
  double odometry_ms = 0.0;  ///< [ms] total wall time of the odometry (motion) updates
  long odometry_samples = 0;
  double first_fix_s = std::numeric_limits<double>::quiet_NaN();  ///< [s] time of the first fix

  double mean_frame_ms() const { return poses.empty() ? 0.0 : frame_ms / static_cast<double>(poses.size()); }
  /// Frame updates plus every odometry update between frames, per frame.
  double mean_cycle_ms() const {
    return poses.empty() ? 0.0 : (frame_ms + odometry_ms) / static_cast<double>(poses.size());
  }
  double mean_odometry_ms() const {
    return odometry_samples ? odometry_ms / static_cast<double>(odometry_samples) : 0.0;
  }
};

/// The paper's table values for one trajectory and one method.
struct PaperRow {
  double position_rmse, position_min, position_max;           ///< [m]
  double orientation_rmse, orientation_min, orientation_max;  ///< [deg]
};

/// One trajectory shape: the truth per frame and both localizers' tracks.
struct ShapeRun {
  std::string key;           ///< "c", "x", "zigzag" (results.json, file names)
  std::string title;         ///< "C", "X", "zigzag"
  int paper_trajectory = 0;  ///< the paper's "Trajectory n" (1 = C, 2 = X, 3 = zigzag)
  PaperRow paper_ilm{}, paper_amcl{};
  double laps = 0.0;
  double first_lap_end_s = 0.0;  ///< [s] end of the entry and the first lap (the paper plots only that)
  std::vector<double> t;         ///< [s] frame stamps
  std::vector<Pose2> truth;      ///< T_world_body per frame
  Track ilm, amcl;
};

inline double degrees(double radians) {
  return radians * 180.0 / M_PI;
}

/// Figures and CSV of one shape (trajectory plot, error-over-time plot, per-frame CSV); appends the
/// file names to `files`.
void write_shape_outputs(const Context& context, const ShapeRun& run, std::vector<std::string>& files);

/// The REPORT.md section: setup, the paper's table with ours beside it, times, the agreement sentence.
std::string report_of(const std::vector<ShapeRun>& runs, int particles);

}  // namespace ilm::experiments::field_test
