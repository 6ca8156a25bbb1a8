// ilm-perception: the perception adapter. Reads `detections` (metric points in the camera frame)
// and `camera_detections` (pixels, the camera model and pose: projected onto the field with their
// covariances, docs/camera.md) of one robot, filters them (common/core detection_filter.hpp) and
// publishes `landmarks` (body frame) and `health` (docs/services.md, "ilm-perception"). A recorded
// log reaches it through ilm-log-player; an MCAP recording (ilm-monitor's run.mcap, a ROS 2 bag)
// through --replay FILE.mcap: its frames instead of the live topics, at their pace, and its odometry
// on `odometry` (docs/services.md, "ilm-perception --replay").
//
//   ilm-perception [--domain N] [--robot-id ID] [--config FILE] [--dds-profiles FILE] [--duration S]
//                  [--process-name NAME] [--robot FILE]
//                  [--min-confidence C] [--min-range M] [--max-range M] [--max-age S]
//                  [--replay FILE.mcap [--replay-topic T]... [--replay-robot ID] [--as-fast-as-possible]
//                   [--wait-for-subscriber S]]
#include "perception_component.hpp"

int main(int argc, char** argv) {
  return ilm::dds::run_component(argc, argv, ilm::perception_component());
}
