#pragma once
// ilm-perception as a component (ilm/dds/service.hpp): its options and how its service is made,
// for its own executable (main.cpp) and for ilm-node (services/ilm-node).

#include "ilm/dds/service.hpp"

namespace ilm {

/// "perception": detections and camera_detections -> landmarks (perception_service.hpp).
dds::Component perception_component();

}  // namespace ilm
