#pragma once
// Small files a process keeps for the instance that replaces it (ilm-fusion's checkpoint,
// ilm-sim's resume point): where they live by default and how they are written, so that a killed
// process never leaves half a file behind.

#include <string>

namespace ilm {

/// `text` (a robot id: free text) as one path element: anything but letters, digits, '-' and '_'
/// becomes '_'.
std::string safe_file_name(std::string text);

/// $XDG_RUNTIME_DIR (else /tmp)/ilm-<process>-<robot>-domain<N>.json, so that two robots or two
/// test domains on one machine never read each other's file.
std::string runtime_file_path(const std::string& process, const std::string& robot_id, int domain);

/// Writes `text` to `path` atomically (a temporary file of this process renamed over it); false,
/// with the reason in `error`, on failure.
bool write_file_atomically(const std::string& path, const std::string& text, std::string& error);

}  // namespace ilm
