#pragma once
// What a solver process brings to the shared solver node (solver_node.hpp): its algorithm and
// nothing else. The node owns the topics, the frame checks, the fused state, the control commands
// and health, so that ilm-solver (ILM) and ilm-amcl (aMCL) behave alike on the wire and no reader
// can tell which one runs; each service implements only this interface.
//
// The node calls every method with its own lock held, one call at a time, from DDS listener
// threads. An algorithm with inputs of its own (aMCL's odometry reader) guards them itself.

#include <chrono>
#include <string>
#include <vector>

#include "ilm/core/model/landmark.hpp"
#include "ilm/core/model/pose2.hpp"
#include "ilm/dds/fused_prior.hpp"
#include "ilm_msgs/ilm_msgs.h"

namespace ilm {

/// A frame the node has taken in: this robot's, well-formed and on the timeline.
struct SolverFrame {
  double t;                                      ///< [s] observation stamp
  const std::vector<Observation>& observations;  ///< p_body, from the sample
  const msg::Landmarks& sample;                  ///< its stamp and frame id go into the estimate
  const std::string& robot_id;                   ///< the estimate's key
  const std::string& solver_name;                ///< the estimate's `solver` field
  std::chrono::steady_clock::time_point solve_started;

  /// [us] since solving began: the estimate's solve_time_us. Read it as soon as the algorithm is
  /// done, so that converting the result does not count as solving.
  double solve_time_us() const {
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - solve_started)
        .count();
  }
};

struct SolverAnswer {
  msg::PoseEstimate estimate;  ///< sent for every frame, invalid ones too, so that readers see why
  /// The algorithm found the frame malformed: counted in health.dropped, and it does not move the
  /// timeline (a malformed frame must not push it).
  bool invalid_input = false;
};

class SolverAlgorithm {
 public:
  virtual ~SolverAlgorithm() = default;

  /// Solves `frame`. `prior` is the robot's fused state when the node finds it a usable guess now
  /// (fused_prior.hpp: sharp, current, not within a while after a pose command), else nullptr.
  virtual SolverAnswer solve(const SolverFrame& frame, const dds::FusedPrior* prior) = 0;
  /// CONTROL_SET_POSE: the robot is at `T_world_body` (finite) as of the frame stamped
  /// `last_frame_stamp` [s], the last one taken.
  virtual void set_pose(const Pose2& T_world_body, double last_frame_stamp) = 0;
  /// CONTROL_RELOCALIZE: the robot may be anywhere; localize globally again.
  virtual void relocalize() = 0;
  /// The GameController says the robot is penalized and carried (ilm/core/game): use no frame
  /// until the next place(). An algorithm without a notion of it ignores it.
  virtual void hold() {}
  /// The game put the robot at one of `hypotheses` (empty: the rules' start poses), in the own half
  /// when `own_half_only`. An algorithm that cannot start from hypotheses localizes globally.
  virtual void place(const std::vector<Pose2>& /*hypotheses*/, bool /*own_half_only*/) { relocalize(); }
  /// Where the robot's teammates stand (ilm/core/team/standing_teammates.hpp), before every frame
  /// when the process reads its team's team/pose (--team). An algorithm that cannot use it ignores it.
  virtual void set_teammates(const std::vector<Eigen::Vector2d>& /*positions*/) {}
  /// Whether a pose command also forgets the fused state received before it. Both algorithms
  /// ignore the fused state for a while after a command (it still holds the pose the operator
  /// overrode); ILM also drops it, aMCL keeps it (the node hands it on only while it is current).
  virtual bool forgets_prior_on_command() const = 0;
  /// Samples of its own inputs it dropped as malformed (aMCL: odometry), added to health.dropped.
  /// The one call made without the node's lock (health, from main's thread): keep it atomic.
  virtual unsigned long long dropped_inputs() const { return 0; }
};

}  // namespace ilm
