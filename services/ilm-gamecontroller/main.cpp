// ilm-gamecontroller: the RoboCup GameController's packets (RoboCupGameControlData 18 and 19, UDP
// port 3838) -> `game_state` of one robot, and its fused pose -> the return packets (RGrt 4, port
// 3939), with `health` (docs/services.md, "ilm-gamecontroller").
//
//   ilm-gamecontroller --team N --player N [--listen-address A] [--port P] [--return-address A]
//                      [--return-port P] [--silence-timeout S] [--return-period S]
//                      [--domain N] [--robot-id ID] [--dds-profiles FILE] [--duration S] [--process-name
//                      NAME]
//
// The default listen address is 127.0.0.1, like every other socket of the project; on a field the
// GameController broadcasts, so a robot there binds 0.0.0.0 (README, "A real GameController").
#include "gamecontroller_component.hpp"

int main(int argc, char** argv) {
  return ilm::dds::run_component(argc, argv, ilm::gamecontroller_component());
}
