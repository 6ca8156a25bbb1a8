#include "live_view.hpp"

#include <unistd.h>

#include <cctype>
#include <cmath>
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

/// One line per robot of the team: as the reader holds it, or that it holds none.
void team_lines(const MonitorSnapshot& counters, std::vector<std::string>& out) {
  if (counters.team.empty()) return;
  if (counters.team_members.empty()) out.push_back("  team " + counters.team + ": no team/pose yet");
  for (const std::string& robot : counters.team_members) {
    const Teammate* held = nullptr;
    for (const Teammate& mate : counters.teammates)
      if (mate.sample.robot_id == robot) held = &mate;
    std::string line = "  " + counters.team + "/" + robot + ": ";
    if (!held) {
      out.push_back(line + "NOT HELD (no team/pose within its max age)");
      continue;
    }
    const TeammateSample& s = held->sample;
    line += s.localized ? "localized" : "NOT LOCALIZED";
    line += format(", quality %.2f, age %.3f s", s.quality, held->age);
    out.push_back(line + ", solver " + (s.active_solver.empty() ? "none" : s.active_solver));
  }
}

}  // namespace

LiveView::LiveView(std::FILE* out) : out_(out), terminal_(isatty(fileno(out)) != 0) {}

std::vector<std::string> LiveView::lines(const MonitorSnapshot& counters, double now) {
  std::vector<std::string> out;
  const double dt = last_time_ > 0.0 ? now - last_time_ : 0.0;
  for (const auto& [name, p] : counters.processes) {
    std::string line =
        "  " + name + ": " + short_state(p.state) + (now - p.last_stamp < kAliveSeconds ? "" : " (silent)");
    // Rates between two health samples, so that a stall shows within a few seconds.
    if (auto it = last_processes_.find(name); it != last_processes_.end()) {
      const double span = p.last_stamp - it->second.last_stamp;
      if (span > 0.0 && p.received >= it->second.received && p.published >= it->second.published &&
          p.dropped >= it->second.dropped)
        line += format(" in %.0f/s out %.0f/s dropped %.0f/s",
                       static_cast<double>(p.received - it->second.received) / span,
                       static_cast<double>(p.published - it->second.published) / span,
                       static_cast<double>(p.dropped - it->second.dropped) / span);
    }
    out.push_back(line);
  }
  std::string topics = "  topics [Hz]:";
  for (const auto& [topic, n] : counters.counts) {
    const auto it = last_counts_.find(topic);
    const double r = dt > 0.0 && it != last_counts_.end() && n >= it->second
                         ? static_cast<double>(n - it->second) / dt
                         : 0.0;
    topics += " " + topic + format(" %.0f", r);
  }
  out.push_back(topics);
  if (counters.landmarks_gaps.missed() + counters.detections_gaps.missed() > 0)
    out.push_back(format("  frames lost on the way: landmarks %.0f (%.1f %%), detections %.0f",
                         static_cast<double>(counters.landmarks_gaps.missed()),
                         100.0 * counters.landmarks_gaps.missed_fraction(),
                         static_cast<double>(counters.detections_gaps.missed())));
  // The solver fusion follows (pose_estimate is EXCLUSIVE: the monitor sees the primary only).
  if (!counters.source_changes.empty()) {
    const double silent = now - counters.last_estimate_arrival;
    out.push_back("  solver: " + counters.source_changes.back().solver +
                  (silent > 1.0 ? format(" (no estimate for %.1f s)", silent) : "") +
                  format(", %.0f changes", static_cast<double>(counters.source_changes.size() - 1)));
  }
  team_lines(counters, out);
  last_time_ = now;
  last_counts_ = counters.counts;
  last_processes_ = counters.processes;
  return out;
}

void LiveView::update(const MonitorSnapshot& counters, double now) {
  const std::vector<std::string> text = lines(counters, now);
  if (terminal_) {
    // Back over the previous redraw and clear to the end of the screen.
    if (printed_ > 0) std::fprintf(out_, "\033[%zuA\033[J", printed_);
    printed_ = text.size() + 1;
    std::fprintf(out_, "ilm-monitor\n");
  } else {
    std::fprintf(out_, "ilm-monitor status:\n");
  }
  for (const auto& line : text) std::fprintf(out_, "%s\n", line.c_str());
  std::fflush(out_);
}

}  // namespace ilm
