#include "live_view.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <ctime>
#include <string>

#include "report.hpp"

namespace ilm {
namespace {

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, fmt, a, b, c);
  return buffer;
}

/// The state, shouted when it needs attention.
std::string short_state(msg::HealthState state) {
  std::string name = state_name(state);
  if (state == msg::HEALTH_DEGRADED || state == msg::HEALTH_ERROR)
    for (char& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return name;
}

/// "12 s", "2.4 s", "3 min 05 s": how long a robot has been localized or lost.
std::string duration(double s) {
  s = std::max(0.0, s);
  if (s < 10.0) return format("%.1f s", s);
  if (s < 60.0) return format("%.0f s", s);
  return format("%.0f min %02.0f s", std::floor(s / 60.0), std::fmod(std::floor(s), 60.0));
}

/// What one robot's line says, from fused_state (the watched robot) or team/pose (a teammate).
struct RobotState {
  std::string name;
  bool localized = false;
  bool ever_localized = false;  ///< a `localized: false` after a localized one is a lost robot
  double since = 0.0;           ///< [s] how long it has been as it is
  Pose2 pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::string solver;
  const PoseError* error = nullptr;  ///< none without ground truth (or while not localized)
  std::string note;                  ///< e.g. the age of a teammate's pose
};

std::string robot_line(const RobotState& r) {
  std::string line = r.name + ": ";
  if (r.localized)
    line += "localized for " + duration(r.since);
  else if (r.ever_localized)
    line += "LOST for " + duration(r.since);
  else
    line += "NOT LOCALIZED yet";
  line += format(", x %.2f y %.2f m, heading %.1f deg", r.pose.x, r.pose.y,
                 wrap_angle(r.pose.theta) * 180.0 / M_PI);
  line += format(", sigma %.2f m %.1f deg", position_sigma(r.covariance), heading_sigma_deg(r.covariance));
  line += ", solver " + (r.solver.empty() ? std::string("none") : r.solver);
  if (r.error && r.localized)
    line += format(", error %.2f m %.1f deg", r.error->position_m, r.error->heading_deg);
  return line + r.note;
}

/// The watched robot's line from its newest fused_state.
std::string own_robot_line(const MonitorSnapshot& counters, const std::string& robot_id, double now,
                           bool ever_localized) {
  if (!counters.fused) return robot_id + ": no fused_state yet";
  const FusedView& f = *counters.fused;
  RobotState r;
  r.name = robot_id;
  r.localized = f.localized;
  r.ever_localized = ever_localized;
  r.since = now - counters.localized_change;
  r.pose = f.pose;
  r.covariance = f.covariance;
  r.solver = f.solver;
  r.error = counters.fused_error ? &*counters.fused_error : nullptr;
  if (now - f.arrival > 1.0) r.note = " (no fused_state for " + duration(now - f.arrival) + ")";
  return robot_line(r);
}

/// One line per other robot of the team, from the team/pose the reader holds.
void team_lines(const MonitorSnapshot& counters, const std::string& robot_id, double now,
                std::vector<std::string>& out) {
  if (counters.team.empty()) return;
  if (counters.team_members.empty()) out.push_back("team " + counters.team + ": no team/pose yet");
  for (const std::string& robot : counters.team_members) {
    const Teammate* held = nullptr;
    for (const Teammate& mate : counters.teammates)
      if (mate.sample.robot_id == robot) held = &mate;
    const std::string name = counters.team + "/" + robot;
    if (robot == robot_id) {
      // The watched robot has its line from fused_state: here only how fresh its team/pose is.
      out.push_back(name + ": team/pose " +
                    (held ? format("age %.3f s", held->age) : std::string("NOT HELD")));
      continue;
    }
    if (!held) {
      out.push_back(name + ": NOT HELD (no team/pose within its max age)");
      continue;
    }
    const TeammateSample& s = held->sample;
    RobotState r;
    r.name = name;
    r.localized = s.localized;
    // Since its last change as the monitor saw it (the samples' stamps are the system clock too).
    if (const auto l = counters.team_localization.find(robot); l != counters.team_localization.end()) {
      r.since = now - l->second.change_stamp;
      r.ever_localized = l->second.ever_localized;
    }
    r.pose = s.pose;
    r.covariance = s.covariance;
    r.solver = s.active_solver;
    const auto error = counters.team_errors.find(robot);
    r.error = error != counters.team_errors.end() ? &error->second : nullptr;
    r.note = format(", age %.3f s", held->age);
    out.push_back(robot_line(r));
  }
}

/// The processes packed several to a line: "name: state in/out per s" (dropped only when any).
void process_lines(const MonitorSnapshot& counters, const std::map<std::string, ProcessStatus>& last,
                   double now, std::vector<std::string>& out) {
  constexpr std::size_t kWidth = 79;  // an 80-column terminal's
  std::string line = "processes:";
  const std::size_t indent = line.size();
  for (const auto& [name, p] : counters.processes) {
    std::string entry =
        name + " " + short_state(p.state) + (now - p.last_stamp < kAliveSeconds ? "" : " (silent)");
    // Rates between two health samples, so that a stall shows within a few seconds.
    if (auto it = last.find(name); it != last.end()) {
      const double span = p.last_stamp - it->second.last_stamp;
      if (span > 0.0 && p.received >= it->second.received && p.published >= it->second.published &&
          p.dropped >= it->second.dropped) {
        entry += format(" %.0f>%.0f/s", static_cast<double>(p.received - it->second.received) / span,
                        static_cast<double>(p.published - it->second.published) / span);
        if (p.dropped > it->second.dropped)
          entry += format(" DROPPED %.0f/s", static_cast<double>(p.dropped - it->second.dropped) / span);
      }
    }
    if (line.size() > indent && line.size() + 2 + entry.size() > kWidth) {
      out.push_back(line);
      line = std::string(indent, ' ');
    }
    line += (line.size() > indent ? ", " : " ") + entry;
  }
  if (line.size() > indent) out.push_back(line);
}

/// `line` as lines of at most `width` characters, broken after ", " where it can be (cut where
/// not), the continuations indented.
void fit(std::string line, std::size_t width, std::vector<std::string>& out) {
  const std::string indent = "    ";
  bool first = true;
  while (line.size() > width) {
    std::size_t at = line.rfind(", ", width - 1);
    const std::size_t keep = at != std::string::npos && at > indent.size() ? at + 1 : width;
    out.push_back(line.substr(0, keep));
    line = indent + line.substr(keep + (line.compare(keep, 1, " ") == 0 ? 1 : 0));
    first = false;
  }
  if (!first && line == indent) return;
  out.push_back(line);
}

}  // namespace

double position_sigma(const Eigen::Matrix3d& c) {
  // The larger eigenvalue of the symmetric 2 x 2 block [[a, b], [b, d]].
  const double a = c(0, 0), d = c(1, 1), b = 0.5 * (c(0, 1) + c(1, 0));
  const double larger = 0.5 * (a + d) + std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  return std::sqrt(std::max(0.0, larger));
}

double heading_sigma_deg(const Eigen::Matrix3d& c) {
  return std::sqrt(std::max(0.0, c(2, 2))) * 180.0 / M_PI;
}

LiveView::LiveView(std::FILE* out, std::string robot_id)
    : out_(out), robot_id_(std::move(robot_id)), terminal_(isatty(fileno(out)) != 0) {}

std::vector<std::string> LiveView::lines(const MonitorSnapshot& counters, double now) {
  std::vector<std::string> out;
  const double dt = last_time_ > 0.0 ? now - last_time_ : 0.0;
  // Localized once: a fused_state that is not localized now is a lost robot, not a starting one.
  if (counters.fused && counters.fused->localized) ever_localized_ = true;
  out.push_back(own_robot_line(counters, robot_id_, now, ever_localized_));
  team_lines(counters, robot_id_, now, out);
  // The solver fusion follows (pose_estimate is EXCLUSIVE: the monitor sees the primary only):
  // worth a line when it changed or fell silent.
  if (!counters.source_changes.empty()) {
    const double silent = now - counters.last_estimate_arrival;
    const std::size_t changes = counters.source_changes.size() - 1;
    if (changes > 0 || silent > 1.0)
      out.push_back("pose_estimate from " + counters.source_changes.back().solver +
                    (silent > 1.0 ? format(", none for %.1f s", silent) : "") +
                    format(changes == 1 ? ", %.0f solver change" : ", %.0f solver changes",
                           static_cast<double>(changes)));
  }
  process_lines(counters, last_processes_, now, out);
  std::string topics;
  for (const auto& [topic, n] : counters.counts) {
    const auto it = last_counts_.find(topic);
    const double r = dt > 0.0 && it != last_counts_.end() && n >= it->second
                         ? static_cast<double>(n - it->second) / dt
                         : 0.0;
    topics += (topics.empty() ? "topics [Hz]: " : ", ") + topic + format(" %.0f", r);
  }
  if (!topics.empty()) out.push_back(topics);
  if (counters.landmarks_gaps.missed() + counters.detections_gaps.missed() > 0)
    out.push_back(format("frames lost on the way: landmarks %.0f (%.1f %%), detections %.0f",
                         static_cast<double>(counters.landmarks_gaps.missed()),
                         100.0 * counters.landmarks_gaps.missed_fraction(),
                         static_cast<double>(counters.detections_gaps.missed())));
  last_time_ = now;
  last_counts_ = counters.counts;
  last_processes_ = counters.processes;
  return out;
}

void LiveView::update(const MonitorSnapshot& counters, double now) {
  std::vector<std::string> text = lines(counters, now);
  if (!terminal_) {
    std::fprintf(out_, "ilm-monitor status:\n");
    for (const auto& line : text) std::fprintf(out_, "  %s\n", line.c_str());
    std::fflush(out_);
    return;
  }
  // A line wider than the terminal would wrap by itself and the cursor would not come back over
  // all of it: broken after a comma, so that the robot's error is not cut off. A frame taller
  // than the terminal could not be redrawn in place: cut to its height.
  winsize size{};
  if (ioctl(fileno(out_), TIOCGWINSZ, &size) == 0 && size.ws_col > 10 && size.ws_row > 2) {
    std::vector<std::string> fitted;
    for (const std::string& line : text) fit(line, size.ws_col - 1, fitted);
    text = std::move(fitted);
    if (text.size() + 2 > size.ws_row) text.resize(size.ws_row - 2);
  }
  std::fputs(kFrameBegin, out_);
  // Back over the previous redraw and clear to the end of the screen.
  if (printed_ > 0) std::fprintf(out_, "\r\033[%zuA\033[J", printed_);
  printed_ = text.size() + 1;
  const std::time_t seconds = static_cast<std::time_t>(now);
  char clock[16] = "";
  if (std::tm local{}; localtime_r(&seconds, &local)) std::strftime(clock, sizeof clock, "%H:%M:%S", &local);
  std::fprintf(out_, "ilm-monitor %s\n", clock);
  for (const auto& line : text) std::fprintf(out_, "%s\n", line.c_str());
  std::fputs(kFrameEnd, out_);
  std::fflush(out_);
}

}  // namespace ilm
