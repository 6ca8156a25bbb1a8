#pragma once
// The once-a-second status, essentials first: one line per robot (localized or lost and for how
// long, the fused pose, its uncertainty, the active solver and, in simulation, its error against
// the ground truth), then the processes and the topics' rates. On a terminal it redraws in place
// with ANSI escapes, each redraw bracketed as a synchronized update (DEC mode 2026): terminals draw
// it at once, and ilm-launch, which hands the monitor a pseudo-terminal of its own when it runs on
// one, takes each bracket as one frame to keep at the bottom of its screen. Otherwise (a pipe, a
// file, CI) it prints plain lines, since escapes would only garble a log.

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "monitor_app.hpp"

namespace ilm {

/// The bytes that open and close one redraw on a terminal (ilm-launch looks for them).
inline constexpr const char* kFrameBegin = "\033[?2026h";
inline constexpr const char* kFrameEnd = "\033[?2026l";

class LiveView {
 public:
  /// `robot_id`: the watched robot, whose line comes from fused_state.
  LiveView(std::FILE* out, std::string robot_id);
  /// Prints the status for `counters` (MonitorApp::counters()) at system time `now` [s].
  void update(const MonitorSnapshot& counters, double now);
  /// The lines update() prints, without escapes (for tests and plain output).
  std::vector<std::string> lines(const MonitorSnapshot& counters, double now);

 private:
  std::FILE* out_;
  std::string robot_id_;
  bool terminal_;
  bool ever_localized_ = false;  // the watched robot was localized once: not localized now is lost
  std::size_t printed_ = 0;      // lines of the previous redraw, to move the cursor back over them
  double last_time_ = 0.0;
  std::map<std::string, unsigned long long> last_counts_;
  std::map<std::string, ProcessStatus> last_processes_;
};

/// The 1-sigma position uncertainty [m] of a (x, y, theta) covariance: the square root of the
/// larger eigenvalue of its x-y block (the error ellipse's semi-major axis).
double position_sigma(const Eigen::Matrix3d& covariance);
/// The 1-sigma heading uncertainty [deg].
double heading_sigma_deg(const Eigen::Matrix3d& covariance);

}  // namespace ilm
