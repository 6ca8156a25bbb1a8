#pragma once
// ilm-gamecontroller as a service of the shared skeleton (ilm/dds/service.hpp): the UDP socket
// read every 20 ms, `game_state` published on every change and once a second, return packets with
// the fused pose from `fused_state` once a second, and `health` once a second with the datagrams
// counted by what became of them.

#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "gamecontroller_app.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/health_reporter.hpp"
#include "ilm/dds/service.hpp"
#include "ilm/gamecontroller/udp_socket.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm {

struct GameControllerOptions {
  std::string listen_address = "127.0.0.1";  ///< a real field: 0.0.0.0 (the controller broadcasts)
  int port = gamecontroller::kDataPort;
  std::string return_address;  ///< "": the GameController's own address, once heard
  int return_port = gamecontroller::kReturnPort;
};

/// The game_state sample of `view` for `robot_id` at `now` [s, steady clock, as the view's];
/// `wall_now` [s since the epoch] dates the packet.
msg::GameState to_game_state(const GameControllerView& view, const GameControllerAppConfig& config,
                             const std::string& robot_id, double now, double wall_now);

class GameControllerService : public dds::ServiceApplication {
 public:
  GameControllerService(dds::Participant& participant, const dds::ServiceOptions& shared,
                        const GameControllerAppConfig& config, const GameControllerOptions& options,
                        std::unique_ptr<UdpSocket> socket);
  void stop() override;

 private:
  std::chrono::milliseconds tick_period() const override { return std::chrono::milliseconds(20); }
  bool tick() override;
  void publish_health() override;
  void publish_state_locked(double now);
  void send_return_locked(double now);

  std::string robot_id_;
  GameControllerOptions options_;
  std::mutex mutex_;  // guards the app: the main thread's ticks and the fused_state callback
  GameControllerApp app_;
  std::unique_ptr<UdpSocket> socket_;  ///< bound before the participant existed
  dds::HealthReporter health_;  ///< received: datagrams and fused states; published: game_state samples
  dds::Writer<msg::GameState, msg::GameStatePubSubType> game_state_;
  // Reader last: destroyed first, so no callback runs into a half-destroyed service.
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused_state_;
};

}  // namespace ilm
