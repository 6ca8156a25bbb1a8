#pragma once
// The bookkeeping that lets a fusion filter take delayed pose estimates (paper, "Filtering"): an
// ILM pose is stamped with the exposure time of its frame, older than the odometry already
// integrated when it arrives. FusionHistory keeps a bounded, time-ordered history of events
// (odometry samples and pose estimates), places a late one at its stamp and replays the later ones
// through the filter, so that the result equals that of a filter fed every event in stamp order.
// It owns the rules both EkfFusion (the EKF) and ParticleFusion follow: input validation, the
// window and capacity, the odometry checks (backwards, jumped, rebase) and the zero-order hold of
// the odometry velocity.
//
// The filter's own state is not kept here: the history hands out slots, 0 .. capacity, one for
// the state before the oldest event and one for the state after every event, and the filter keeps
// its states in arrays of that size (a particle set is too large to copy into every history
// entry). A slot stays with its event while the event is in the history. No allocation after
// construction.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "ilm/core/fusion/pose_ekf.hpp"
#include "ilm/core/fusion/pose_fusion.hpp"
#include "ilm/core/model/pose2.hpp"

namespace ilm {

/// The history's settings, shared by EkfFusion and ParticleFusion: the window of late estimates
/// and the checks on odometry.
struct FusionHistoryConfig {
  double buffer_seconds = 2.0;  ///< [s] history kept for replay; older estimates are rejected
  /// Events kept at most (odometry at 100 Hz plus estimates at up to 100 Hz over 2 s fit in 512);
  /// when full, the oldest is dropped and the effective window gets shorter.
  std::size_t capacity = 512;
  double max_speed = 10.0;     ///< [m/s] odometry faster than this on either axis is malformed
  double max_yaw_rate = 20.0;  ///< [rad/s] likewise
  /// [s] an estimate stamped this far after the newest event is malformed (a bogus stamp would
  /// otherwise move the window past all odometry to come).
  double max_estimate_lead = 0.5;
  /// [s] odometry stamped this long after the previous sample is not placed (a bogus stamp would
  /// move the whole window past the odometry to come): dropped as Jumped. A shorter gap is bridged
  /// as the odometry timeout says.
  double max_odometry_gap = 10.0;
  /// [s] an odometry sample's velocity holds for at most this long after its stamp (a few lost
  /// best-effort samples). For the time beyond it that passes without odometry (a stalled walking
  /// engine or state estimator), up to the next event, the robot's motion is unknown but bounded:
  /// the state does not move, and its covariance grows by (gap_max_speed * t)^2 per axis and
  /// (gap_max_turn_rate * t)^2 in heading (at most pi^2), so that the next estimate is not gated out
  /// as implausible. The same growth covers the odometry dropped before a rebase. > 0.
  double odometry_timeout = 0.25;
  double gap_max_speed = 2.0;      ///< [m/s] >= 0; the tracker's jump test assumes the same bound
  double gap_max_turn_rate = 6.0;  ///< [rad/s] >= 0
  /// After this many odometry samples in a row that cannot be placed (backwards, too old or
  /// jumped: the source's clock really jumped), the new timeline is taken: the history is dropped
  /// and the current state continues from the next sample, without integrating the jump.
  int rebase_after = 100;
};

/// The variance (x [m^2], y [m^2], theta [rad^2]) a state gains in `seconds` of unknown motion
/// (FusionHistoryConfig::odometry_timeout); the heading's at most pi^2.
Eigen::Vector3d unknown_motion_variance(const FusionHistoryConfig& config, double seconds);

/// One input of a fusion filter.
struct FusionEvent {
  enum class Kind {
    Odometry,  ///< `odometry` holds from t until the next sample
    Estimate,  ///< the pose measurement `z` with covariance `r`, gated by the filter
    Restore,   ///< the state `z` with covariance `r`, taken as it is
  };
  double t = 0.0;  ///< [s] stamp
  Kind kind = Kind::Odometry;
  Odometry odometry;
  Pose2 z;
  Eigen::Matrix3d r = Eigen::Matrix3d::Zero();

  bool is_estimate() const { return kind != Kind::Odometry; }
};

class FusionHistory {
 public:
  /// What a filter gives the history: one step, and what to do when the timeline changes.
  class Filter {
   public:
    /// Writes into slot `after` the state after `event`, from the state in slot `before`, which is
    /// stamped t_before [s] (-inf before any event). `velocity` is the one that held from t_before
    /// to event.t, but only until `held_until` [s] (the odometry timeout after its sample's stamp;
    /// +inf when it has no end): the last odometry sample's; before the first sample, this
    /// sample's, the best guess for the gap (a restored state is stamped before this instance's
    /// odometry); nullptr for an estimate before any odometry. From held_until to event.t the
    /// motion is unknown: unknown_motion_variance.
    virtual FusionOutcome step(const FusionEvent& event, const Odometry* velocity, double held_until,
                               double t_before, std::size_t before, std::size_t after) = 0;
    /// The history was dropped for a new timeline: the state in `slot` now refers to time t, and
    /// the robot moved unseen for `unknown_seconds` (the odometry that could not be placed).
    virtual void rebased(std::size_t slot, double t, double unknown_seconds) = 0;

   protected:
    ~Filter() = default;
  };

  explicit FusionHistory(const FusionHistoryConfig& config);

  /// Forgets every event. The returned slot (the newest state's, still holding it) is the state
  /// at time t, which the caller writes.
  std::size_t reset(double t);
  /// Validates the input, places it at its stamp and replays the later events through `filter`.
  FusionOutcome add_odometry(double t, const Odometry& odometry, Filter& filter);
  FusionOutcome add_estimate(double t, const Pose2& z, const Eigen::Matrix3d& r, Filter& filter);
  FusionOutcome restore(double t, const Pose2& pose, const Eigen::Matrix3d& covariance, Filter& filter);

  /// Slots there are: capacity + 1.
  std::size_t slots() const { return config_.capacity + 1; }
  /// The slot of the state after the newest event.
  std::size_t newest_slot() const { return newest().slot; }
  /// [s] stamp of the newest event; -inf before any event.
  double newest_stamp() const { return entries_.empty() ? base_time_ : entries_.back().event.t; }
  std::size_t size() const { return entries_.size(); }
  /// Events re-processed by the last call that placed one (1 when the event was the newest).
  std::size_t last_replayed() const { return last_replayed_; }

 private:
  /// The odometry velocity in force after an event (zero-order hold).
  struct Hold {
    bool known = false;
    Odometry velocity;
    double since = 0.0;  ///< [s] the sample's stamp
  };
  /// Where a state is kept, and the velocity that holds after it.
  struct StateRef {
    std::size_t slot = 0;
    Hold hold;
  };
  struct Entry {
    FusionEvent event;
    FusionOutcome outcome = FusionOutcome::Predicted;
    StateRef after;  ///< the event keeps its slot for its whole life in the history
  };

  const StateRef& newest() const { return entries_.empty() ? base_ : entries_.back().after; }
  bool too_far_ahead(double t) const;
  /// add_estimate and restore: the same checks, another kind of event.
  FusionOutcome add_pose(FusionEvent::Kind kind, double t, const Pose2& z, const Eigen::Matrix3d& r,
                         Filter& filter);
  FusionOutcome insert(const FusionEvent& event, Filter& filter);
  /// Recomputes entries_[from..] from the state before `from`.
  void replay(std::size_t from, Filter& filter);
  void drop_oldest();
  /// Every slot but `keep` is free again (the history was dropped).
  void free_all_slots_except(std::size_t keep);

  FusionHistoryConfig config_;
  std::vector<Entry> entries_;  ///< sorted by t; capacity reserved once
  std::vector<std::size_t> free_slots_;
  StateRef base_;                   ///< the state before the oldest entry
  double base_time_;                ///< [s] time of base_
  double last_odometry_time_;       ///< [s] for the backwards check, survives trimming
  int unplaceable_odometry_ = 0;    ///< odometry samples in a row dropped as backwards, old, jumped
  double first_unplaceable_ = 0.0;  ///< [s] stamp of the first of them
  std::size_t last_replayed_ = 0;
};

}  // namespace ilm
