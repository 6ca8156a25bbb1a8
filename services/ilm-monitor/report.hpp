#pragma once
// report.json of a monitored run (README, "DDS services", ilm-monitor): accuracy of fused_state
// against ground truth, frame-to-fused latency, counts, lost samples, process health.

#include <nlohmann/json.hpp>
#include <string>

#include "monitor_app.hpp"

namespace ilm {

/// A process is alive when its last health is younger than this [s] (health comes every second).
constexpr double kAliveSeconds = 3.0;

/// The report for `snapshot` at system time `now` [s].
/// "starting", "ok", "degraded", "error", "stopping" (the report's and the live view's spelling).
const char* state_name(msg::HealthState state);

nlohmann::json make_report(const MonitorSnapshot& snapshot, double now);
/// Writes `report` to `path` (through a temporary file, so a reader never sees half of it).
void write_report(const std::string& path, const nlohmann::json& report);

}  // namespace ilm
