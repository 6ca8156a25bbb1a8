#pragma once
// Which solver's pose_estimate the readers take (hot swap between the solvers). The topic has EXCLUSIVE
// ownership (config/dds/loopback.xml): every reader takes the samples of the strongest live writer
// of the robot's instance, and falls back to the next one when that writer misses its 200 ms
// deadline. A solver's strength follows from its rank (--strength N) and from the last
// CONTROL_SWAP_SOLVER command it saw:
//
//   eligible (no command yet, or the command named this solver):  kEligibleBonus + N
//   demoted  (the command named another solver):                  N
//
// Why not simply raise the named solver's strength: Fast DDS 2.9 readers apply a writer's new
// strength at once when the writer owns the instance (DataReaderInstance::
// writer_update_its_ownership_strength re-elects the owner among the known strengths), but a
// non-owner's raise only counts once its later samples carry it, which can take more than a second
// (a lowered owner's change counts much sooner). With the bonus, a swap always lowers the current owner
// below the solver it names, and the readers switch within one frame.

#include <condition_variable>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "ilm/dds/participant_entity.hpp"

namespace ilm::dds {

/// A solver's strength: its rank and whether a command demoted it. Thread-safe.
class SolverOwnership {
 public:
  /// Added to the rank of every solver that may be primary.
  static constexpr int kEligibleBonus = 1000;

  /// `name` as in pose_estimate.solver; `rank` in [0, kEligibleBonus).
  SolverOwnership(std::string name, int rank);

  /// Sets the strength into a writer's QoS before the writer is created (Writer's `adjust`).
  void configure(eprosima::fastdds::dds::DataWriterQos& qos) const;
  /// The strength after a CONTROL_SWAP_SOLVER naming `primary`.
  int strength_for(const std::string& primary) const;
  void set_demoted(bool demoted);
  int strength() const;
  const std::string& name() const { return name_; }

 private:
  const std::string name_;
  const int rank_;
  mutable std::mutex mutex_;
  bool demoted_ = false;
};

/// Applies swap commands to a writer on its own thread. DataWriter::set_qos (which Fast DDS 2.9
/// allows on an enabled writer for ownership_strength) must not run inside a listener callback:
/// called from the `control` reader's callback while other listener threads of the process were
/// writing, it deadlocked ilm-amcl here. Construct it after the writer, so it stops first.
class OwnershipSwitcher {
 public:
  OwnershipSwitcher(SolverOwnership& ownership, WriterEntity& writer);
  ~OwnershipSwitcher();
  OwnershipSwitcher(const OwnershipSwitcher&) = delete;
  OwnershipSwitcher& operator=(const OwnershipSwitcher&) = delete;

  /// From any thread (a listener): make `primary` the primary solver, soon.
  void request(const std::string& primary);

 private:
  void run();

  SolverOwnership& ownership_;
  WriterEntity& writer_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<std::string> pending_;  ///< the primary of the newest unapplied command
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace ilm::dds
