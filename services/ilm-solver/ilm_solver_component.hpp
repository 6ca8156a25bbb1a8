#pragma once
// ilm-solver as a component (solver-common/solver_process.hpp), for its own executable (main.cpp) and
// for ilm-node (services/ilm-node).

#include "ilm/dds/service.hpp"

namespace ilm {

/// "solver": landmarks -> pose_estimate by ILM (ilm_solver_algorithm.hpp), the primary (strength 20).
dds::Component ilm_solver_component();

}  // namespace ilm
