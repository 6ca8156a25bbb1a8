// ilm-ctl: sends one operator command on `control` and exits once the solvers have it, or shows
// what the robot's services last published (docs/services.md).
//
//   ilm-ctl [--domain N] [--robot-id ID] [--dds-profiles FILE] [--readers N] [--timeout S] COMMAND
//     primary SOLVER       make SOLVER ("ilm", "amcl": pose_estimate.solver) the primary solver
//     relocalize           the solvers and fusion forget the pose; the solvers localize globally
//     set-pose X Y THETA   the robot is at (X, Y) [m] facing THETA [rad] (world frame)
//     status               the last `game_state` (ilm-gamecontroller) and `fused_state` of the robot
//
// `control` is reliable and transient local: the command is written once at least --readers
// readers (each solver and fusion has one) are matched, and the tool waits until they acknowledged
// it. The sample dies with this process's writer, but fusion writes the last swap command again as
// its own durable sample, so a solver started later (a restarted ILM solver) still learns who is
// primary; set-pose and relocalize are events, not kept. `status` reads the two transient-local
// topics as a late joiner: it prints their last samples as soon as it has both, or what it has at
// --timeout, and exits 1 only when it saw neither.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <optional>
#include <thread>

#include "ilm/dds/control.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/game_state.hpp"
#include "ilm/dds/participant.hpp"
#include "ilm/dds/service.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace {

/// `ilm-ctl status`: the last game_state and fused_state of `robot_id`, on standard output.
int show_status(int domain, const std::string& profiles, const std::string& robot_id, double timeout) {
  std::mutex mutex;
  std::optional<ilm::msg::GameState> game;
  std::optional<ilm::msg::FusedState> fused;
  ilm::dds::Participant participant(domain, profiles, "ilm-ctl");
  ilm::dds::Reader<ilm::msg::GameState, ilm::msg::GameStatePubSubType> game_reader(
      participant, "game_state",
      [&](const ilm::msg::GameState& s, const ilm::dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        game = s;
      },
      ilm::dds::for_robot(robot_id));
  ilm::dds::Reader<ilm::msg::FusedState, ilm::msg::FusedStatePubSubType> fused_reader(
      participant, "fused_state",
      [&](const ilm::msg::FusedState& s, const ilm::dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        fused = s;
      },
      ilm::dds::for_robot(robot_id));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  const auto have_both = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    return game && fused;
  };
  while (!have_both() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::lock_guard<std::mutex> lock(mutex);
  std::printf("%s on domain %d\n", robot_id.c_str(), domain);
  if (game)
    std::printf("  game: %s\n", ilm::dds::describe(*game, ilm::dds::now_seconds()).c_str());
  else
    std::printf("  game: no game_state within %.1f s (no ilm-gamecontroller for this robot)\n", timeout);
  if (fused) {
    const double age = ilm::dds::now_seconds() - ilm::dds::to_seconds(fused->stamp());
    std::printf("  pose: x %.3f m, y %.3f m, theta %.3f rad, %s, solver '%s', %.1f s ago\n",
                fused->pose().x(), fused->pose().y(), fused->pose().theta(),
                fused->localized() ? "localized" : "not localized", fused->last_solver().c_str(), age);
  } else {
    std::printf("  pose: no fused_state within %.1f s\n", timeout);
  }
  std::fflush(stdout);
  return game || fused ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ilm;
  CLI::App cli{"Operator commands on the `control` topic: primary solver, relocalize, set pose."};
  int domain = 0, readers = 1;
  double timeout = 5.0;
  std::string robot_id = "robot1", profiles = ilm::dds::default_profiles_path(), solver;
  double x = 0.0, y = 0.0, theta = 0.0;
  ilm::dds::add_domain_options(cli, domain, profiles);
  ilm::dds::add_robot_option(cli, robot_id, "robot the command is for");
  cli.add_option("--readers", readers, "wait for this many control readers (one per solver, one in fusion)")
      ->check(CLI::Range(1, 64));
  cli.add_option("--timeout", timeout, "[s] give up when the readers are not there by then")
      ->check(CLI::PositiveNumber);
  cli.require_subcommand(1);
  CLI::App* primary = cli.add_subcommand("primary", "make SOLVER the primary solver");
  primary->add_option("solver", solver, "pose_estimate.solver of the new primary (ilm, amcl)")->required();
  CLI::App* relocalize = cli.add_subcommand("relocalize", "localize globally again");
  CLI::App* set_pose = cli.add_subcommand("set-pose", "the robot is at X Y THETA (world frame, m, rad)");
  set_pose->add_option("x", x, "[m]")->required();
  set_pose->add_option("y", y, "[m]")->required();
  set_pose->add_option("theta", theta, "[rad]")->required();
  CLI::App* status = cli.add_subcommand("status", "show the robot's last game_state and fused_state");
  CLI11_PARSE(cli, argc, argv);
  spdlog::set_default_logger(spdlog::stderr_color_mt("ilm-ctl"));

  try {
    if (status->parsed()) return show_status(domain, profiles, robot_id, timeout);
    msg::Control command;
    if (primary->parsed())
      command = ilm::dds::make_control(robot_id, msg::CONTROL_SWAP_SOLVER, {}, solver);
    else if (relocalize->parsed())
      command = ilm::dds::make_control(robot_id, msg::CONTROL_RELOCALIZE);
    else
      command = ilm::dds::make_control(robot_id, msg::CONTROL_SET_POSE, Pose2{x, y, theta});
    ilm::dds::Participant participant(domain, profiles, "ilm-ctl");
    ilm::dds::Writer<msg::Control, msg::ControlPubSubType> writer(participant, "control");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
    while (writer.matched() < readers && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (writer.matched() < readers) {
      spdlog::error("{} of {} control readers on domain {} after {} s: command not sent", writer.matched(),
                    readers, domain, timeout);
      return 1;
    }
    command.stamp(ilm::dds::to_stamp(ilm::dds::now_seconds()));  // when it is sent, not when the tool started
    if (!writer.write(command)) throw std::runtime_error("cannot write the control sample");
    if (!writer.entity().wait_for_acknowledgments(
            std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(timeout)))) {
      spdlog::error("the command was not acknowledged by every control reader within {} s", timeout);
      return 1;
    }
    spdlog::info("sent to {} control readers on domain {}", writer.matched(), domain);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
