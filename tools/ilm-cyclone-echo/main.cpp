// ilm-cyclone-echo: reads a topic of the service set with Eclipse Cyclone DDS, another vendor than
// the services' Fast DDS, and prints every sample as one JSON line. It is the check behind "plain
// IDL, so another vendor's DDS can read every topic" (docs/topics-and-qos.md): its types come from
// idl/ilm_msgs.idl through Cyclone's own IDL compiler, and it links no Fast DDS.
//
//   ilm-cyclone-echo --topic fused_state|pose_estimate|odometry|landmarks [--domain N]
//                    [--duration S] [--config FILE]
//
// Reader QoS per topic: what the topic's writers offer needs to match it (config/dds/topics.xml):
// pose_estimate's EXCLUSIVE ownership must be requested as EXCLUSIVE, the rest is the weakest
// request that still matches (best effort, volatile), except fused_state's transient local, so that
// a late reader gets the last state as the services' readers do.
#include <dds/dds.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ilm_msgs.h"

namespace {

std::atomic<bool> g_stop{false};

using Json = nlohmann::json;

std::int64_t stamp_ns(const ilm_msg_TimeStamp& s) {
  return static_cast<std::int64_t>(s.sec) * 1000000000LL + static_cast<std::int64_t>(s.nanosec);
}
Json pose_json(const ilm_msg_Pose2D& p) {
  return {{"x", p.x}, {"y", p.y}, {"theta", p.theta}};
}
Json covariance_json(const double (&c)[9]) {
  return Json(std::vector<double>(c, c + 9));
}

/// One topic: its Cyclone type, how to print a sample, and the QoS to request.
struct TopicSpec {
  const dds_topic_descriptor_t* descriptor;
  Json (*to_json)(const void* sample);
  bool reliable;
  bool transient_local;
  bool exclusive_ownership;
};

Json fused_state_json(const void* sample) {
  const auto& f = *static_cast<const ilm_msg_FusedState*>(sample);
  return {{"robot_id", f.robot_id},          {"stamp_ns", stamp_ns(f.stamp)},
          {"pose", pose_json(f.pose)},       {"covariance", covariance_json(f.covariance)},
          {"localized", f.localized},        {"last_solver", f.last_solver},
          {"last_frame_id", f.last_frame_id}};
}

Json pose_estimate_json(const void* sample) {
  const auto& e = *static_cast<const ilm_msg_PoseEstimate*>(sample);
  return {{"robot_id", e.robot_id},
          {"stamp_ns", stamp_ns(e.stamp)},
          {"solver", e.solver},
          {"pose", pose_json(e.pose)},
          {"covariance", covariance_json(e.covariance)},
          {"status", static_cast<int>(e.status)},
          {"mean_error", e.mean_error},
          {"inliers", e.inliers},
          {"frame_id", e.frame_id}};
}

Json odometry_json(const void* sample) {
  const auto& o = *static_cast<const ilm_msg_Odometry*>(sample);
  return {{"robot_id", o.robot_id},
          {"stamp_ns", stamp_ns(o.stamp)},
          {"v_forward", o.v_forward},
          {"v_side", o.v_side},
          {"yaw_rate", o.yaw_rate}};
}

Json landmarks_json(const void* sample) {
  const auto& l = *static_cast<const ilm_msg_Landmarks*>(sample);
  Json items = Json::array();
  for (std::uint32_t k = 0; k < l.items._length; ++k) {
    const ilm_msg_LandmarkDetection& d = l.items._buffer[k];
    items.push_back({{"type", static_cast<int>(d.type)},
                     {"x", d.x},
                     {"y", d.y},
                     {"confidence", d.confidence},
                     {"covariance", std::vector<double>(d.covariance, d.covariance + 4)}});
  }
  return {
      {"robot_id", l.robot_id}, {"stamp_ns", stamp_ns(l.stamp)}, {"frame_id", l.frame_id}, {"items", items}};
}

const std::map<std::string, TopicSpec>& topics() {
  static const std::map<std::string, TopicSpec> table{
      {"fused_state", {&ilm_msg_FusedState_desc, fused_state_json, true, true, false}},
      {"pose_estimate", {&ilm_msg_PoseEstimate_desc, pose_estimate_json, true, false, true}},
      {"odometry", {&ilm_msg_Odometry_desc, odometry_json, false, false, false}},
      {"landmarks", {&ilm_msg_Landmarks_desc, landmarks_json, false, false, false}},
  };
  return table;
}

/// Exits with the reason when a Cyclone call returned an error.
dds_entity_t check(dds_entity_t result, const std::string& what) {
  if (result < 0) {
    std::cerr << "ilm-cyclone-echo: cannot create the " << what << ": " << dds_strretcode(-result) << "\n";
    std::exit(1);
  }
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Prints every sample of a service-set topic, read with Eclipse Cyclone DDS, as a JSON line."};
  std::string topic_name;
  int domain = 0;
  double duration = 0.0;
  std::string config = std::string(ILM_SOURCE_DIR) + "/config/dds/cyclonedds_loopback.xml";
  std::vector<std::string> names;
  for (const auto& [name, spec] : topics()) names.push_back(name);
  cli.add_option("--topic", topic_name, "topic to read")->required()->check(CLI::IsMember(names));
  cli.add_option("--domain", domain, "DDS domain id")->envname("ILM_DDS_DOMAIN")->check(CLI::Range(0, 232));
  cli.add_option("--duration", duration, "stop after this many seconds (0: at SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--config", config, "Cyclone DDS configuration (default: loopback only)")
      ->check(CLI::ExistingFile);
  CLI11_PARSE(cli, argc, argv);
  const TopicSpec& spec = topics().at(topic_name);

  std::signal(SIGINT, [](int) { g_stop = true; });
  std::signal(SIGTERM, [](int) { g_stop = true; });

  // The configuration for this domain only; without it Cyclone would use its defaults (multicast
  // on every interface), which the network rule forbids here.
  check(dds_create_domain(static_cast<dds_domainid_t>(domain), ("file://" + config).c_str()), "domain");
  const dds_entity_t participant =
      check(dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr), "participant");
  const dds_entity_t topic =
      check(dds_create_topic(participant, spec.descriptor, topic_name.c_str(), nullptr, nullptr), "topic");
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, spec.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_durability(qos, spec.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_ownership(qos, spec.exclusive_ownership ? DDS_OWNERSHIP_EXCLUSIVE : DDS_OWNERSHIP_SHARED);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 64);
  const dds_entity_t reader = check(dds_create_reader(participant, topic, qos, nullptr), "reader");
  dds_delete_qos(qos);
  const dds_entity_t waitset = check(dds_create_waitset(participant), "waitset");
  check(dds_waitset_attach(waitset, check(dds_create_readcondition(reader, DDS_ANY_STATE), "read condition"),
                           reader),
        "waitset attachment");

  using Clock = std::chrono::steady_clock;
  const Clock::time_point end =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(duration));
  constexpr int kBatch = 32;
  void* samples[kBatch] = {};
  dds_sample_info_t infos[kBatch];
  while (!g_stop && (duration <= 0.0 || Clock::now() < end)) {
    dds_waitset_wait(waitset, nullptr, 0, DDS_MSECS(50));  // wakes for data, or to check the time
    const int taken = dds_take(reader, samples, infos, kBatch, kBatch);
    for (int i = 0; i < taken; ++i)
      if (infos[i].valid_data) std::cout << spec.to_json(samples[i]).dump() << "\n";
    if (taken > 0) dds_return_loan(reader, samples, taken);
    std::cout.flush();
  }
  dds_delete(DDS_CYCLONEDDS_HANDLE);
  return 0;
}
