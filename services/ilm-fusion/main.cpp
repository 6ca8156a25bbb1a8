// ilm-fusion: the odometry/pose fusion process. Reads `odometry` and `pose_estimate`, publishes
// `fused_state` on every odometry sample and after every fused estimate, and `health` every second
// (README, "Processes and topics"). On start it resumes from the transient-local `fused_state` of
// its robot when a previous instance's writer still holds one, else from the checkpoint file a
// killed instance left behind (state_file.hpp); a clean stop removes the checkpoint. It shares the
// fused state with the team on `team/pose` (partition team_<team>) at --team-rate (team_sharing.hpp).
//
//   ilm-fusion [--domain N] [--robot-id ID] [--config FILE] [--dds-profiles FILE]
//              [--buffer-seconds S] [--state-file PATH] [--state-max-age S] [--duration S]
//              [--process-name NAME] [--team NAME] [--team-rate HZ]
#include "fusion_component.hpp"

int main(int argc, char** argv) {
  return ilm::dds::run_component(argc, argv, ilm::fusion_component());
}
