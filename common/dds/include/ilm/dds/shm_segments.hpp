#pragma once
// Fast DDS's shared-memory files in /dev/shm that no live process owns. Each Fast DDS segment
// (`fastrtps_<id>`, a participant's or a port's) comes with a lock file `fastrtps_<id>_el` that its
// owner holds with flock() while it lives, and ports with a semaphore `sem.fastrtps_<id>_mutex`.
// A clean exit removes all three; a process killed with SIGKILL (or crashed) leaves them behind,
// and Fast DDS never reclaims a participant's segment. This is what `fastdds shm clean` does,
// without needing the Python tool on a robot.

#include <chrono>
#include <string>
#include <vector>

namespace ilm::dds {

/// Names (without directory) of the Fast DDS segments in `dir` whose lock no process holds and
/// whose lock file is at least `min_age` old (a segment being created is not yet locked).
std::vector<std::string> orphaned_shm_segments(const std::string& dir = "/dev/shm",
                                               std::chrono::seconds min_age = std::chrono::seconds(2));

/// Removes the orphaned segments (each with its lock file and semaphore); returns how many.
std::size_t remove_orphaned_shm_segments(const std::string& dir = "/dev/shm",
                                         std::chrono::seconds min_age = std::chrono::seconds(2));

}  // namespace ilm::dds
