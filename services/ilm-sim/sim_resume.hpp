#pragma once
// ilm-sim's resume point. ilm-sim stands in for the robot and the world around it, and the world
// does not start again when a process does: while it runs, once a second, ilm-sim writes when its
// simulation time 0 was (system clock) and what it simulates (robot, shape, seed). An instance
// started after it ended without finishing its run (SIGKILL, SIGTERM, a crash, and ilm-launch
// restarted it) resumes at the simulation time of now, from a point at most max_age old: the robot
// kept walking meanwhile, as a real one does while its software restarts, and nothing downstream
// sees a kidnapping back to the touch line. Finishing the run (laps or duration) removes the file.

#include <cstdint>
#include <optional>
#include <string>

#include "ilm/config/sim_config.hpp"

namespace ilm {

struct SimResumePoint {
  std::string robot_id, shape;
  std::uint32_t seed = 0;
  std::int64_t start_ns = 0;  ///< [ns since the epoch] simulation time 0
  double written_at = 0.0;    ///< [s, system clock] when it was written: its age at load time
};

/// Writes `point` to `path` atomically; false with the reason in `error` on failure.
bool write_resume_point(const std::string& path, const SimResumePoint& point, std::string& error);

/// The resume point in `path` if there is one of this run (`config`'s robot, shape and seed),
/// written at most `max_age` [s] before `now` [s, system clock], and not after it. Otherwise
/// nullopt, with the reason in `why` when a file was there but not taken (empty when there was
/// none): a malformed file, another run's, or a stale one is ignored, never an error.
std::optional<SimResumePoint> load_resume_point(const std::string& path, const SimConfig& config,
                                                double max_age, double now, std::string& why);

}  // namespace ilm
