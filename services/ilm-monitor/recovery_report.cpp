#include "recovery_report.hpp"

#include <algorithm>

namespace ilm {
namespace {

/// The game states whose arrival lies in [t0, t1], and the one in force at t0.
std::vector<const GameStateChange*> states_over(const std::vector<GameStateChange>& timeline, double t0,
                                                double t1) {
  std::vector<const GameStateChange*> out;
  for (const GameStateChange& g : timeline) {
    if (g.time <= t0) {
      if (out.empty())
        out.push_back(&g);
      else
        out.front() = &g;
    } else if (g.time <= t1) {
      out.push_back(&g);
    }
  }
  return out;
}

}  // namespace

RecoveryEvents recovery_events(const MonitorSnapshot& snapshot) {
  RecoveryEvents out;
  std::vector<RecoveryEvent>& events = out.events;
  const std::vector<GameStateChange>& timeline = snapshot.game_states;
  for (std::size_t k = 1; k < timeline.size(); ++k) {
    if (timeline[k - 1].penalized && !timeline[k].penalized)
      events.push_back({timeline[k].time, RecoveryEventKind::Unpenalized});
    if (!timeline[k - 1].penalized && timeline[k].penalized) out.interruptions.push_back(timeline[k].time);
  }
  for (const double jump : find_truth_jumps(snapshot.stats.truth())) {
    const std::vector<const GameStateChange*> around = states_over(timeline, jump, jump + kAnnounceDelay);
    const bool carried =
        std::any_of(around.begin(), around.end(), [](const GameStateChange* g) { return g->penalized; });
    if (carried) {
      out.interruptions.push_back(jump);
      continue;
    }
    const bool off_play = std::any_of(around.begin(), around.end(),
                                      [](const GameStateChange* g) { return g->state != "playing"; });
    events.push_back({jump, off_play ? RecoveryEventKind::Placed : RecoveryEventKind::Kidnapped});
  }
  std::sort(events.begin(), events.end(),
            [](const RecoveryEvent& a, const RecoveryEvent& b) { return a.time < b.time; });
  return out;
}

nlohmann::json recoveries_report(const MonitorSnapshot& snapshot) {
  using nlohmann::json;
  const RecoveryEvents events = recovery_events(snapshot);
  const std::vector<Recovery> recoveries =
      measure_recoveries(snapshot.stats.truth(), snapshot.stats.fused(), events.events, events.interruptions);
  json out = json::array();
  for (const Recovery& r : recoveries)
    out.push_back({{"time", r.event.time},
                   {"event", to_string(r.event.kind)},
                   {"recovered", r.recovered_after.has_value()},
                   {"recovery_s", r.recovered_after ? json(*r.recovered_after) : json(nullptr)},
                   {"mirror_taken", r.mirror_taken},
                   {"window_s", r.window_end - r.event.time},
                   {"fused_states", r.fused_states}});
  return out;
}

}  // namespace ilm
