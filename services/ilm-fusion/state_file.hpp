#pragma once
// ilm-fusion's checkpoint: the last fused state, written a few times a second to a small JSON file
// (atomically: a temporary file renamed over the old one), so that an instance started after the
// previous one was killed (SIGKILL, a crash: no DDS writer is left to hand over its transient-local
// sample) resumes from where the robot was instead of waiting for the solver's next good frame.
// It also holds the operator's last solver swap, which fusion keeps for the solvers.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "ilm/core/model/pose2.hpp"

namespace ilm {

struct FusionCheckpoint {
  std::string robot_id;
  double stamp = 0.0;       ///< [s] time of the state, in the stamps' clock (odometry's)
  double written_at = 0.0;  ///< [s] system clock when it was written: its age at load time
  Pose2 pose;               ///< T_world_body [m, rad]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  std::string last_solver;
  unsigned long long last_frame_id = 0;
  /// The operator's last CONTROL_SWAP_SOLVER of this run, which fusion keeps on `control`:
  /// the solver it made primary ("" for none) and the command's stamp [ns since the epoch, exact:
  /// the copies of one command are told apart by it]. A restarted fusion keeps it again, so that
  /// solvers restarted with it stay as the operator left them.
  std::string primary_solver;
  std::int64_t primary_stamp_ns = 0;
};

/// Writes `checkpoint` to `path` atomically; false (and errno-style text in `error`) on failure.
bool write_checkpoint(const std::string& path, const FusionCheckpoint& checkpoint, std::string& error);

/// The checkpoint in `path`, if the file exists and is well formed; a malformed file gives
/// nullopt with the reason in `error` (never an exception: a broken file must not stop fusion).
std::optional<FusionCheckpoint> read_checkpoint(const std::string& path, std::string& error);

/// Default location: $XDG_RUNTIME_DIR (else /tmp)/ilm-fusion-<robot>-domain<N>.json, so that two
/// robots or two test domains on one machine never read each other's state.
std::string default_checkpoint_path(const std::string& robot_id, int domain);

}  // namespace ilm
