// ilm-ros-cyclone-peer: plays a ROS 2 node against ilm-ros-bridge with Eclipse Cyclone DDS, another
// vendor than the bridge's Fast DDS: its endpoints are what rmw_cyclonedds_cpp makes for a ROS 2
// node (topic rt/<ns>/<name>, type pkg::msg::dds_::Name_, no key, SHARED ownership, the default
// partition, ROS's default and sensor-data QoS). Its types come from idl/ros's .msg files through
// Cyclone's own IDL compiler (idlc), and it links no Fast DDS and none of the bridge's code.
//
//   ilm-ros-cyclone-peer [--domain N] [--namespace NS] [--echo ilm/pose,ilm/status,tf]
//                        [--script FILE] [--wait-match S] [--duration S] [--config FILE]
//
// --echo prints each sample of those topics as a JSON line {"topic": ..., ...}, and once per
// matched bridge writer a line {"matched": topic, "type_name", "ownership", "partitions", "keyed"}.
// --script publishes JSON lines (and says, once its writers matched or --wait-match passed, how
// many readers each has: {"writer_matched": topic, "readers": N}), each {"topic":
// "odom"|"vision/markings"|"vision/goalposts"| "initialpose", "at": S [, "every": S, "until": S], fields...}
// at `at` seconds after every writer of the script matched a reader (and then every `every` s until `until`),
// stamped with the system clock unless the line gives "sec" and "nanosec". Fields: odom {v_forward, v_side,
// yaw_rate, x, y, yaw, frame_id ("odom"), child_frame_id ("base_footprint")}; vision/markings {frame_id
// ("base_footprint"), intersections [{x, y, rays, confidence}]}; vision/goalposts {frame_id,
// posts [{x, y, confidence}]}; initialpose {x, y, yaw, frame_id ("map")}.
#include <dds/dds.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ilm_ros_msgs.h"

namespace {

std::atomic<bool> g_stop{false};
using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;

dds_entity_t check(dds_entity_t result, const std::string& what) {
  if (result < 0) {
    std::cerr << "ilm-ros-cyclone-peer: cannot create the " << what << ": " << dds_strretcode(-result)
              << "\n";
    std::exit(1);
  }
  return result;
}

char* dup(const std::string& text) {
  return dds_string_dup(text.c_str());
}

std::int64_t stamp_ns(const builtin_interfaces_msg_dds__Time_& t) {
  return static_cast<std::int64_t>(t.sec) * 1000000000LL + t.nanosec;
}

void set_stamp(builtin_interfaces_msg_dds__Time_& t, const Json& line) {
  if (line.contains("sec")) {
    t.sec = line.at("sec").get<std::int32_t>();
    t.nanosec = line.at("nanosec").get<std::uint32_t>();
    return;
  }
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  t.sec = static_cast<std::int32_t>(ns / 1000000000LL);
  t.nanosec = static_cast<std::uint32_t>(ns % 1000000000LL);
}

// The ROS 2 QoS profiles (rmw_qos_profile_default, rmw_qos_profile_sensor_data): Cyclone's
// defaults are SHARED ownership, volatile, no partition, as ROS's.
dds_qos_t* ros_qos(bool sensor_data) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, sensor_data ? DDS_RELIABILITY_BEST_EFFORT : DDS_RELIABILITY_RELIABLE,
                       DDS_MSECS(100));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, sensor_data ? 5 : 10);
  return qos;
}

std::string dds_topic(const std::string& ns, const std::string& name) {
  return "rt" + ns + "/" + name;
}

Json pose_json(const void* data) {
  const auto& s = *static_cast<const geometry_msgs_msg_dds__PoseWithCovarianceStamped_*>(data);
  const auto& p = s.pose.pose;
  return {{"stamp_ns", stamp_ns(s.header.stamp)},
          {"frame_id", s.header.frame_id ? s.header.frame_id : ""},
          {"position", {p.position.x, p.position.y, p.position.z}},
          {"orientation", {p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w}},
          {"covariance", std::vector<double>(s.pose.covariance, s.pose.covariance + 36)}};
}

Json status_json(const void* data) {
  const auto& a = *static_cast<const diagnostic_msgs_msg_dds__DiagnosticArray_*>(data);
  Json statuses = Json::array();
  for (std::uint32_t i = 0; i < a.status._length; ++i) {
    const auto& s = a.status._buffer[i];
    Json values = Json::object();
    for (std::uint32_t k = 0; k < s.values._length; ++k)
      values[s.values._buffer[k].key] = s.values._buffer[k].value;
    statuses.push_back({{"level", s.level},
                        {"name", s.name},
                        {"message", s.message},
                        {"hardware_id", s.hardware_id},
                        {"values", values}});
  }
  return {{"stamp_ns", stamp_ns(a.header.stamp)}, {"status", statuses}};
}

Json tf_json(const void* data) {
  const auto& m = *static_cast<const tf2_msgs_msg_dds__TFMessage_*>(data);
  Json transforms = Json::array();
  for (std::uint32_t i = 0; i < m.transforms._length; ++i) {
    const auto& t = m.transforms._buffer[i];
    transforms.push_back(
        {{"stamp_ns", stamp_ns(t.header.stamp)},
         {"frame_id", t.header.frame_id},
         {"child_frame_id", t.child_frame_id},
         {"translation", {t.transform.translation.x, t.transform.translation.y, t.transform.translation.z}},
         {"rotation",
          {t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w}}});
  }
  return {{"transforms", transforms}};
}

struct EchoSpec {
  const dds_topic_descriptor_t* descriptor;
  Json (*to_json)(const void*);
};

const std::map<std::string, EchoSpec>& echo_topics() {
  static const std::map<std::string, EchoSpec> table = {
      {"ilm/pose", {&geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc, pose_json}},
      {"ilm/status", {&diagnostic_msgs_msg_dds__DiagnosticArray__desc, status_json}},
      {"tf", {&tf2_msgs_msg_dds__TFMessage__desc, tf_json}},
  };
  return table;
}

struct Echo {
  std::string name;
  EchoSpec spec;
  dds_entity_t reader;
  std::set<dds_instance_handle_t> reported;
};

// One line per newly matched writer: what a ROS 2 reader's matching depends on.
void report_matches(Echo& echo) {
  dds_instance_handle_t handles[16];
  const dds_return_t n = dds_get_matched_publications(echo.reader, handles, 16);
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, 16); ++i) {
    if (!echo.reported.insert(handles[i]).second) continue;
    dds_builtintopic_endpoint_t* endpoint = dds_get_matched_publication_data(echo.reader, handles[i]);
    if (!endpoint) continue;
    dds_ownership_kind_t ownership = DDS_OWNERSHIP_SHARED;
    dds_qget_ownership(endpoint->qos, &ownership);
    uint32_t count = 0;
    char** partitions = nullptr;
    Json partition_list = Json::array();
    if (dds_qget_partition(endpoint->qos, &count, &partitions)) {
      for (uint32_t k = 0; k < count; ++k) {
        partition_list.push_back(partitions[k]);
        dds_free(partitions[k]);
      }
      dds_free(partitions);
    }
    // The last octet of an RTPS GUID is the entity kind: 0x02 a writer with a key, 0x03 without.
    const unsigned kind = endpoint->key.v[15];
    std::cout << Json{{"matched", echo.name},
                      {"topic_name", endpoint->topic_name},
                      {"type_name", endpoint->type_name},
                      {"ownership", ownership == DDS_OWNERSHIP_SHARED ? "shared" : "exclusive"},
                      {"partitions", partition_list},
                      {"keyed", kind == 0x02}}
                     .dump()
              << "\n";
    dds_builtintopic_free_endpoint(endpoint);
  }
}

struct Publisher {
  dds_entity_t writer;
  bool sensor_data;
};

void publish(const Json& line, const std::map<std::string, Publisher>& writers) {
  const std::string topic = line.at("topic");
  const dds_entity_t writer = writers.at(topic).writer;
  if (topic == "odom") {
    nav_msgs_msg_dds__Odometry_ m{};
    set_stamp(m.header.stamp, line);
    m.header.frame_id = dup(line.value("frame_id", "odom"));
    m.child_frame_id = dup(line.value("child_frame_id", "base_footprint"));
    m.pose.pose.position.x = line.value("x", 0.0);
    m.pose.pose.position.y = line.value("y", 0.0);
    const double yaw = line.value("yaw", 0.0);
    m.pose.pose.orientation.z = std::sin(yaw / 2);
    m.pose.pose.orientation.w = std::cos(yaw / 2);
    m.twist.twist.linear.x = line.value("v_forward", 0.0);
    m.twist.twist.linear.y = line.value("v_side", 0.0);
    m.twist.twist.angular.z = line.value("yaw_rate", 0.0);
    dds_write(writer, &m);
    nav_msgs_msg_dds__Odometry__free(&m, DDS_FREE_CONTENTS);
  } else if (topic == "vision/markings") {
    soccer_vision_3d_msgs_msg_dds__MarkingArray_ m{};
    set_stamp(m.header.stamp, line);
    m.header.frame_id = dup(line.value("frame_id", "base_footprint"));
    const Json items = line.value("intersections", Json::array());
    m.intersections._length = m.intersections._maximum = static_cast<uint32_t>(items.size());
    m.intersections._buffer = static_cast<soccer_vision_3d_msgs_msg_dds__MarkingIntersection_*>(
        dds_alloc(sizeof(soccer_vision_3d_msgs_msg_dds__MarkingIntersection_) *
                  std::max<std::size_t>(items.size(), 1)));
    m.intersections._release = true;
    for (std::size_t i = 0; i < items.size(); ++i) {
      auto& out = m.intersections._buffer[i];
      std::memset(&out, 0, sizeof out);
      out.center.x = items[i].at("x");
      out.center.y = items[i].at("y");
      out.num_rays = items[i].at("rays");
      out.confidence.confidence = items[i].value("confidence", -1.0f);
    }
    dds_write(writer, &m);
    soccer_vision_3d_msgs_msg_dds__MarkingArray__free(&m, DDS_FREE_CONTENTS);
  } else if (topic == "vision/goalposts") {
    soccer_vision_3d_msgs_msg_dds__GoalpostArray_ m{};
    set_stamp(m.header.stamp, line);
    m.header.frame_id = dup(line.value("frame_id", "base_footprint"));
    const Json items = line.value("posts", Json::array());
    m.posts._length = m.posts._maximum = static_cast<uint32_t>(items.size());
    m.posts._buffer = static_cast<soccer_vision_3d_msgs_msg_dds__Goalpost_*>(
        dds_alloc(sizeof(soccer_vision_3d_msgs_msg_dds__Goalpost_) * std::max<std::size_t>(items.size(), 1)));
    m.posts._release = true;
    for (std::size_t i = 0; i < items.size(); ++i) {
      auto& out = m.posts._buffer[i];
      std::memset(&out, 0, sizeof out);
      out.bb.center.position.x = items[i].at("x");
      out.bb.center.position.y = items[i].at("y");
      out.bb.center.position.z = 0.6;
      out.bb.center.orientation.w = 1.0;
      out.bb.size.x = out.bb.size.y = 0.1;
      out.bb.size.z = 1.2;
      out.confidence.confidence = items[i].value("confidence", -1.0f);
    }
    dds_write(writer, &m);
    soccer_vision_3d_msgs_msg_dds__GoalpostArray__free(&m, DDS_FREE_CONTENTS);
  } else if (topic == "initialpose") {
    geometry_msgs_msg_dds__PoseWithCovarianceStamped_ m{};
    set_stamp(m.header.stamp, line);
    m.header.frame_id = dup(line.value("frame_id", "map"));
    m.pose.pose.position.x = line.at("x");
    m.pose.pose.position.y = line.at("y");
    const double yaw = line.at("yaw");
    m.pose.pose.orientation.z = std::sin(yaw / 2);
    m.pose.pose.orientation.w = std::cos(yaw / 2);
    // rviz's 2D Pose Estimate: 0.25 m^2 on x and y, (pi/12)^2 on yaw.
    m.pose.covariance[0] = m.pose.covariance[7] = 0.25;
    m.pose.covariance[35] = 0.06853891945200942;
    dds_write(writer, &m);
    geometry_msgs_msg_dds__PoseWithCovarianceStamped__free(&m, DDS_FREE_CONTENTS);
  }
}

const dds_topic_descriptor_t* publish_descriptor(const std::string& topic) {
  if (topic == "odom") return &nav_msgs_msg_dds__Odometry__desc;
  if (topic == "vision/markings") return &soccer_vision_3d_msgs_msg_dds__MarkingArray__desc;
  if (topic == "vision/goalposts") return &soccer_vision_3d_msgs_msg_dds__GoalpostArray__desc;
  if (topic == "initialpose") return &geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc;
  return nullptr;
}

struct Scheduled {
  double at;
  Json line;
  bool operator>(const Scheduled& other) const { return at > other.at; }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Plays a ROS 2 node against ilm-ros-bridge with Eclipse Cyclone DDS."};
  int domain = 0;
  double duration = 0.0, wait_match = 10.0;
  std::string ns, echo_list, script_path;
  std::string config = std::string(ILM_SOURCE_DIR) + "/config/dds/cyclonedds_loopback.xml";
  cli.add_option("--domain", domain, "DDS domain id")->envname("ILM_DDS_DOMAIN")->check(CLI::Range(0, 232));
  cli.add_option("--namespace", ns, "ROS namespace (\"\" or /robot1)");
  cli.add_option("--echo", echo_list, "topics to print, comma-separated: ilm/pose, ilm/status, tf");
  cli.add_option("--script", script_path, "JSON lines to publish")->check(CLI::ExistingFile);
  cli.add_option("--wait-match", wait_match, "[s] the longest wait for the script's writers to match");
  cli.add_option("--duration", duration, "stop after this many seconds (0: at SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--config", config, "Cyclone DDS configuration (default: loopback only)")
      ->check(CLI::ExistingFile);
  CLI11_PARSE(cli, argc, argv);
  if (!ns.empty() && ns.front() != '/') ns = "/" + ns;

  std::signal(SIGINT, [](int) { g_stop = true; });
  std::signal(SIGTERM, [](int) { g_stop = true; });

  std::vector<Json> script;
  if (!script_path.empty()) {
    std::ifstream in(script_path);
    std::string text;
    while (std::getline(in, text))
      if (!text.empty()) script.push_back(Json::parse(text));
  }

  check(dds_create_domain(static_cast<dds_domainid_t>(domain), ("file://" + config).c_str()), "domain");
  const dds_entity_t participant =
      check(dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr), "participant");
  const dds_entity_t waitset = check(dds_create_waitset(participant), "waitset");

  std::vector<Echo> echoes;
  std::stringstream names(echo_list);
  for (std::string name; std::getline(names, name, ',');) {
    if (name.empty()) continue;
    const auto it = echo_topics().find(name);
    if (it == echo_topics().end()) {
      std::cerr << "ilm-ros-cyclone-peer: --echo " << name << ": not one of ilm/pose, ilm/status, tf\n";
      return 2;
    }
    const dds_entity_t topic = check(
        dds_create_topic(participant, it->second.descriptor, dds_topic(ns, name).c_str(), nullptr, nullptr),
        "topic");
    dds_qos_t* qos = ros_qos(false);
    if (name == "tf") dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 100);
    const dds_entity_t reader = check(dds_create_reader(participant, topic, qos, nullptr), "reader");
    dds_delete_qos(qos);
    check(dds_waitset_attach(
              waitset, check(dds_create_readcondition(reader, DDS_ANY_STATE), "read condition"), reader),
          "waitset attachment");
    echoes.push_back({name, it->second, reader, {}});
  }

  std::map<std::string, Publisher> writers;
  for (const Json& line : script) {
    const std::string name = line.at("topic");
    if (writers.count(name)) continue;
    const dds_topic_descriptor_t* descriptor = publish_descriptor(name);
    if (!descriptor) {
      std::cerr << "ilm-ros-cyclone-peer: script topic " << name << " is not one it publishes\n";
      return 2;
    }
    const bool sensor_data = name != "initialpose";
    const dds_entity_t topic = check(
        dds_create_topic(participant, descriptor, dds_topic(ns, name).c_str(), nullptr, nullptr), "topic");
    dds_qos_t* qos = ros_qos(sensor_data);
    writers[name] = {check(dds_create_writer(participant, topic, qos, nullptr), "writer"), sensor_data};
    dds_delete_qos(qos);
  }

  const Clock::time_point start = Clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  // The script's clock starts when every writer has a reader (the bridge), so that no sample is
  // sent before discovery.
  while (!g_stop && elapsed() < wait_match) {
    bool all = true;
    for (const auto& [name, w] : writers) {
      dds_publication_matched_status_t status;
      dds_get_publication_matched_status(w.writer, &status);
      all = all && status.current_count > 0;
    }
    if (all) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (const auto& [name, w] : writers) {
    dds_publication_matched_status_t status;
    dds_get_publication_matched_status(w.writer, &status);
    std::cout << Json{{"writer_matched", name}, {"readers", status.current_count}}.dump() << "\n";
  }
  std::vector<Scheduled> queue;
  for (const Json& line : script) queue.push_back({line.value("at", 0.0), line});
  const double script_start = elapsed();
  constexpr int kBatch = 32;
  void* samples[kBatch] = {};
  dds_sample_info_t infos[kBatch];
  while (!g_stop && (duration <= 0.0 || elapsed() < duration)) {
    const double now = elapsed() - script_start;
    std::vector<Scheduled> next;
    for (Scheduled& s : queue) {
      if (s.at > now) {
        next.push_back(std::move(s));
        continue;
      }
      publish(s.line, writers);
      const double every = s.line.value("every", 0.0);
      if (every > 0.0 && s.at + every < s.line.value("until", 0.0)) next.push_back({s.at + every, s.line});
    }
    queue = std::move(next);
    dds_waitset_wait(waitset, nullptr, 0, DDS_MSECS(echoes.empty() ? 5 : 2));
    for (Echo& echo : echoes) {
      report_matches(echo);
      const int taken = dds_take(echo.reader, samples, infos, kBatch, kBatch);
      for (int i = 0; i < taken; ++i)
        if (infos[i].valid_data) {
          Json j = echo.spec.to_json(samples[i]);
          j["topic"] = echo.name;
          std::cout << j.dump() << "\n";
        }
      if (taken > 0) dds_return_loan(echo.reader, samples, taken);
    }
    std::cout.flush();
  }
  dds_delete(DDS_CYCLONEDDS_HANDLE);
  return 0;
}
