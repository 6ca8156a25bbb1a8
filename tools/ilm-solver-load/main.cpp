// ilm-solver-load: drives a running solver (ilm-solver or ilm-amcl) with simulated `landmarks`
// frames at a fixed rate and measures what comes back on `pose_estimate`: how many frames were
// answered and how long each answer took. With `landmarks` best effort and keep-last-1, a solver
// that cannot keep up does not queue: it skips frames, so "no backlog" means every frame answered
// (the target: at least 2 kHz; docs/performance.md, "The running system"). Prints one JSON line.
//
//   ilm-solver-load --domain N --rate HZ [--duration S] [--robot-id ID] [--seed N]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "ilm/core/evaluation/run_statistics.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/participant.hpp"
#include "ilm/dds/service.hpp"
#include "ilm/sim/camera.hpp"
#include "ilm/sim/trajectory.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm {
namespace {

using Clock = std::chrono::steady_clock;

/// Frames of the robot walking the rectangle, one per 1/rate s of its walk, so that the solver
/// sees the motion between frames it would see at that camera rate.
std::vector<msg::Landmarks> make_frames(double rate, double duration, const std::string& robot_id,
                                        unsigned seed) {
  const FieldMap map = FieldMap::from_dimensions(FieldDimensions::adult_size());
  const sim::Trajectory trajectory =
      sim::Trajectory::make(sim::TrajectoryShape::Rectangle, map.dimensions(), sim::TrajectoryConfig{});
  std::mt19937 rng(seed);
  const sim::CameraModel camera;
  const sim::DetectionNoise noise;  // the paper's +-0.5 m
  const auto count = static_cast<std::size_t>(rate * duration);
  std::vector<msg::Landmarks> frames(count);
  for (std::size_t k = 0; k < count; ++k) {
    // Start after the touch-line entry, where the robot sees the field.
    const double t = 4.0 + static_cast<double>(k) / rate;
    msg::Landmarks& f = frames[k];
    f.robot_id(robot_id);
    f.frame_id(k + 1);
    for (const sim::SimDetection& d : sim::observe(map, trajectory.at(t).pose, camera, noise, rng))
      f.items().push_back(dds::to_msg(d.observation));
  }
  return frames;
}

}  // namespace

int run(int argc, char** argv) {
  CLI::App cli{"Drives a running solver with landmarks frames at a fixed rate; prints a JSON line."};
  int domain = 0;
  double rate = 1000.0, duration = 5.0;
  std::string robot_id = "robot1", profiles = dds::default_profiles_path();
  unsigned seed = 1;
  dds::add_domain_options(cli, domain, profiles);
  cli.add_option("--rate", rate, "frames per second")->check(CLI::Range(1.0, 100000.0));
  cli.add_option("--duration", duration, "seconds of frames")->check(CLI::Range(0.1, 600.0));
  cli.add_option("--robot-id", robot_id, "robot the frames are of");
  cli.add_option("--seed", seed, "detection noise seed");
  CLI11_PARSE(cli, argc, argv);
  try {
    std::vector<msg::Landmarks> frames = make_frames(rate, duration, robot_id, seed);
    std::vector<double> sent_at(frames.size() + 1, 0.0);  // [s] steady clock, by frame id
    std::vector<char> answered(frames.size() + 1, 0);
    std::mutex mutex;
    std::vector<double> latencies;
    latencies.reserve(frames.size());
    unsigned long long ok = 0;
    dds::Participant participant(domain, profiles, "ilm-solver-load");
    dds::Writer<msg::Landmarks, msg::LandmarksPubSubType> writer(participant, "landmarks");
    const Clock::time_point epoch = Clock::now();
    const auto seconds_since = [&] { return std::chrono::duration<double>(Clock::now() - epoch).count(); };
    dds::Reader<msg::PoseEstimate, msg::PoseEstimatePubSubType> reader(
        participant, "pose_estimate", [&](const msg::PoseEstimate& e, const dds::fdds::SampleInfo&) {
          const double now = seconds_since();
          std::lock_guard<std::mutex> lock(mutex);
          const auto id = e.frame_id();
          if (e.robot_id() != robot_id || id == 0 || id >= answered.size() || answered[id]) return;
          answered[id] = 1;
          latencies.push_back(now - sent_at[id]);
          if (e.status() == msg::POSE_OK) ++ok;
        });
    const auto waited = Clock::now();
    while ((writer.matched() == 0 || reader.matched() == 0) &&
           Clock::now() - waited < std::chrono::seconds(10))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (writer.matched() == 0 || reader.matched() == 0) throw std::runtime_error("no solver on this domain");
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // discovery settles

    const Clock::time_point start = Clock::now();
    for (std::size_t k = 0; k < frames.size(); ++k) {
      std::this_thread::sleep_until(start +
                                    std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(static_cast<double>(k) / rate)));
      frames[k].stamp(dds::to_stamp(dds::now_seconds()));
      {
        std::lock_guard<std::mutex> lock(mutex);
        sent_at[k + 1] = seconds_since();
      }
      writer.write(frames[k]);
    }
    const double send_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the last answers

    std::lock_guard<std::mutex> lock(mutex);
    const PercentileSummary latency = summarize(latencies);
    const double answered_fraction =
        static_cast<double>(latencies.size()) / static_cast<double>(frames.size());
    nlohmann::json out{
        {"rate_hz", rate},
        {"achieved_send_rate_hz", static_cast<double>(frames.size()) / send_seconds},
        {"sent", frames.size()},
        {"answered", latencies.size()},
        {"answered_fraction", answered_fraction},
        {"ok_fraction",
         latencies.empty() ? 0.0 : static_cast<double>(ok) / static_cast<double>(latencies.size())},
        {"latency_ms", {{"p50", latency.p50 * 1e3}, {"p99", latency.p99 * 1e3}, {"max", latency.max * 1e3}}}};
    std::cout << out.dump() << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ilm-solver-load: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace ilm

int main(int argc, char** argv) {
  return ilm::run(argc, argv);
}
