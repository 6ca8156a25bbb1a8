#pragma once
// ilm-fusion as a component (ilm/dds/service.hpp): its options and how its service is made, for
// its own executable (main.cpp) and for ilm-node (services/ilm-node).

#include "ilm/dds/service.hpp"

namespace ilm {

/// "fusion": odometry + pose_estimate -> fused_state (fusion_service.hpp).
dds::Component fusion_component();

}  // namespace ilm
