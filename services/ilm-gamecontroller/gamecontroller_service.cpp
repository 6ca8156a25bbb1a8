#include "gamecontroller_service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <utility>

#include "ilm/dds/convert.hpp"

namespace ilm {
namespace {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Far above any datagram the GameController sends (198 bytes); a longer one is read in part,
// its real length known (MSG_TRUNC), and refused as of the wrong length.
constexpr std::size_t kBufferSize = 2048;
// Datagrams read in one tick at most, so that a flood cannot starve game_state and health.
constexpr int kMaxDatagramsPerTick = 256;

}  // namespace

msg::GameState to_game_state(const GameControllerView& view, const GameControllerAppConfig& config,
                             const std::string& robot_id, double now, double wall_now) {
  msg::GameState s;
  s.robot_id(robot_id);
  s.heard(view.heard);
  s.gamecontroller_alive(view.alive);
  s.packet_age(view.packet_age(now));
  s.stamp(view.heard ? dds::to_stamp(wall_now - view.packet_age(now)) : msg::TimeStamp{});
  s.version(view.version);
  s.packet_number(view.packet_number);
  // The IDL's enumerators are the GameController's codes in its order.
  s.state(static_cast<msg::GamePlayState>(view.state));
  s.phase(static_cast<msg::GamePhase>(view.phase));
  s.set_play(static_cast<msg::GameSetPlay>(view.set_play));
  s.stopped(view.stopped);
  s.first_half(view.first_half);
  s.kicking_team(view.kicking_team);
  s.our_kick_off(view.our_kick_off);
  s.secs_remaining(view.secs_remaining);
  s.secondary_time(view.secondary_time);
  s.team_number(static_cast<std::uint8_t>(config.team_number));
  s.player_number(static_cast<std::uint8_t>(config.player_number));
  s.team_index(static_cast<std::uint8_t>(view.team_index));
  s.opponent_team_number(view.opponent_team_number);
  s.own_score(view.own_score);
  s.opponent_score(view.opponent_score);
  s.penalty(static_cast<msg::GamePenalty>(view.robot.penalty));
  s.penalized(view.penalized());
  s.secs_till_unpenalised(view.robot.secs_till_unpenalised);
  s.warnings(view.robot.warnings);
  s.cautions(view.robot.cautions);
  return s;
}

GameControllerService::GameControllerService(dds::Participant& participant, const dds::ServiceOptions& shared,
                                             const GameControllerAppConfig& config,
                                             const GameControllerOptions& options,
                                             std::unique_ptr<UdpSocket> socket)
    : robot_id_(shared.robot_id),
      options_(options),
      app_(config),
      socket_(std::move(socket)),
      health_(participant, shared.process_name, shared.robot_id),
      game_state_(participant, "game_state"),
      fused_state_(
          participant, "fused_state",
          [this](const msg::FusedState& s, const dds::fdds::SampleInfo&) {
            health_.count_received();
            std::lock_guard<std::mutex> lock(mutex_);
            app_.on_fused_pose(s.pose().x(), s.pose().y(), s.pose().theta());
          },
          dds::newest_of_robot("fused_state_latest", shared.robot_id)) {
  spdlog::info(
      "listening for the GameController on {}:{} as team {} player {} ('{}' on domain {}); return "
      "packets to {}:{} every {} s",
      options.listen_address, socket_->port(), config.team_number, config.player_number, robot_id_,
      shared.domain, options.return_address.empty() ? "the GameController" : options.return_address,
      options.return_port, config.return_period);
  std::lock_guard<std::mutex> lock(mutex_);
  publish_state_locked(steady_seconds());  // a late joiner learns at once that nothing is heard yet
}

bool GameControllerService::tick() {
  std::array<std::uint8_t, kBufferSize> buffer{};
  std::lock_guard<std::mutex> lock(mutex_);
  bool changed = false;
  for (int k = 0; k < kMaxDatagramsPerTick; ++k) {
    const auto datagram = socket_->receive(buffer.data(), buffer.size());
    if (!datagram) break;
    health_.count_received();
    const double now = steady_seconds();
    const DatagramResult r =
        app_.on_datagram(buffer.data(), std::min(datagram->size, buffer.size()), datagram->sender, now);
    if (r.outcome == DatagramOutcome::kDropped)
      spdlog::debug("dropped a datagram from {}:{}: {} ({})", ipv4_to_string(datagram->sender),
                    datagram->sender_port, gamecontroller::to_string(r.reason), r.detail);
    // Each change goes out as its own sample: READY then SET in one tick are both seen.
    if (r.changed) {
      publish_state_locked(now);
      changed = true;
    }
  }
  const double now = steady_seconds();
  const bool was_alive = app_.view().alive;
  if (app_.tick(now) || changed) {
    if (was_alive && !app_.view().alive) spdlog::warn("{}", app_.liveness(now));
    if (!changed) publish_state_locked(now);
  }
  send_return_locked(now);
  return true;
}

void GameControllerService::publish_state_locked(double now) {
  health_.count_write(
      game_state_.write(to_game_state(app_.view(), app_.config(), robot_id_, now, dds::now_seconds())));
  app_.published(now);
}

void GameControllerService::send_return_locked(double now) {
  const auto data = app_.return_due(now);
  if (!data) return;
  const auto bytes = gamecontroller::encode_return(*data);
  app_.return_sent(
      socket_->send_to(*app_.return_address(), options_.return_port, bytes.data(), bytes.size()));
}

void GameControllerService::publish_health() {
  const double now = steady_seconds();
  std::lock_guard<std::mutex> lock(mutex_);
  const msg::HealthState state = app_.view().alive ? msg::HEALTH_OK : msg::HEALTH_DEGRADED;
  health_.publish(state, app_.liveness(now) + "; " + app_.health_detail(now),
                  app_.counters().dropped_total());
}

void GameControllerService::stop() {
  const double now = steady_seconds();
  std::lock_guard<std::mutex> lock(mutex_);
  health_.publish(msg::HEALTH_STOPPING, "stopping; " + app_.health_detail(now),
                  app_.counters().dropped_total());
  health_.flush(std::chrono::milliseconds(500));  // the final counters reach the monitor
  const GameControllerCounters& c = app_.counters();
  spdlog::info(
      "stopping after {} datagrams: {} taken, {} for other teams, {} dropped; {} return packets sent",
      c.datagrams, c.taken, c.other_team, c.dropped_total() - c.fused_dropped, c.returns_sent);
}

}  // namespace ilm
