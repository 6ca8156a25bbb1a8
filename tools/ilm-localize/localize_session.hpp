#pragma once
// The loop of ilm-localize, separate from main() so that it reads as the algorithm it runs:
// every frame goes to the Tracker (global localization, then ILM from the previous pose); with
// odometry in the log, an EKF predicts between frames and corrects on every accepted estimate, and
// its pose is the next frame's guess.

#include <iosfwd>
#include <map>
#include <optional>
#include <string>

#include "ilm/core/accuracy.hpp"
#include "ilm/core/pose_ekf.hpp"
#include "ilm/core/tracker.hpp"

namespace ilm {

struct SessionSummary {
  long frames = 0;
  long malformed_lines = 0;
  long odometry_samples = 0;
  std::map<std::string, long> statuses;  ///< frames per output status
  AccuracyStats ilm;                     ///< accepted ILM poses against ground truth
  AccuracyStats fused;                   ///< fused poses against ground truth (fusion on)
  bool fusion = false;
  double mean_solve_us = 0.0;            ///< mean time per frame in the tracker [us]
};

class LocalizeSession {
 public:
  /// `fuse`: "auto" (fuse once odometry appears), "on" or "off".
  LocalizeSession(const FieldMap& map, const IlmConfig& config, const TrackerConfig& tracker_config,
                  std::optional<Pose2> initial, std::string fuse);

  /// Reads the whole log; writes one JSON line per frame to `out`; reports malformed lines on the
  /// log with their line number.
  SessionSummary run(std::istream& in, std::ostream& out, const std::string& source);

 private:
  void advance_odometry(double t);

  Tracker tracker_;
  PoseEkf ekf_;
  std::string fuse_;
  bool fusion_active_ = false;
  Odometry last_odometry_;
  double odometry_time_ = 0.0;
  bool have_odometry_ = false;
};

void print_summary(const SessionSummary& summary, std::ostream& out);

}  // namespace ilm
