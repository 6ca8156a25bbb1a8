#pragma once
// ilm-amcl as a component (solver-common/solver_process.hpp), for its own executable (main.cpp) and
// for ilm-node (services/ilm-node).

#include "ilm/dds/service.hpp"

namespace ilm {

/// "amcl": landmarks + odometry -> pose_estimate by aMCL (amcl_solver_algorithm.hpp), the backup (strength
/// 10).
dds::Component amcl_component();

}  // namespace ilm
