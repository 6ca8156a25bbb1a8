#include "state_file.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ilm/config/runtime_files.hpp"

namespace ilm {

bool write_checkpoint(const std::string& path, const FusionCheckpoint& c, std::string& error) {
  nlohmann::json j;
  j["robot_id"] = c.robot_id;
  j["stamp"] = c.stamp;
  j["written_at"] = c.written_at;
  j["pose"] = {c.pose.x, c.pose.y, c.pose.theta};
  std::vector<double> covariance(c.covariance.data(), c.covariance.data() + 9);
  j["covariance"] = covariance;  // symmetric: storage order does not matter
  j["last_solver"] = c.last_solver;
  j["last_frame_id"] = c.last_frame_id;
  if (!c.primary_solver.empty())
    j["primary"] = {{"solver", c.primary_solver}, {"stamp_ns", c.primary_stamp_ns}};
  return write_file_atomically(path, j.dump() + "\n", error);
}

std::optional<FusionCheckpoint> read_checkpoint(const std::string& path, std::string& error) {
  std::ifstream in(path);
  if (!in) return std::nullopt;  // no checkpoint: a first start, not an error
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    FusionCheckpoint c;
    c.robot_id = j.at("robot_id").get<std::string>();
    c.stamp = j.at("stamp").get<double>();
    c.written_at = j.at("written_at").get<double>();
    const auto pose = j.at("pose").get<std::vector<double>>();
    const auto covariance = j.at("covariance").get<std::vector<double>>();
    if (pose.size() != 3 || covariance.size() != 9)
      throw std::runtime_error("pose needs 3 values, covariance 9");
    c.pose = Pose2{pose[0], pose[1], pose[2]};
    for (int k = 0; k < 9; ++k) c.covariance.data()[k] = covariance[static_cast<std::size_t>(k)];
    c.last_solver = j.value("last_solver", "");
    c.last_frame_id = j.value("last_frame_id", 0ULL);
    if (j.contains("primary")) {  // absent: no swap this run (and files of earlier versions)
      c.primary_solver = j.at("primary").at("solver").get<std::string>();
      c.primary_stamp_ns = j.at("primary").at("stamp_ns").get<std::int64_t>();
      if (c.primary_solver.empty() || c.primary_solver.size() > 32)
        throw std::runtime_error("primary.solver must have 1 to 32 characters");
      if (c.primary_stamp_ns < 0) throw std::runtime_error("primary.stamp_ns is negative");
    }
    if (!std::isfinite(c.stamp) || !std::isfinite(c.written_at) || !c.pose.is_finite() ||
        !c.covariance.allFinite())
      throw std::runtime_error("non-finite value");
    return c;
  } catch (const std::exception& e) {
    error = path + ": malformed fusion checkpoint (" + e.what() + ")";
    return std::nullopt;
  }
}

std::string default_checkpoint_path(const std::string& robot_id, int domain) {
  return runtime_file_path("fusion", robot_id, domain);
}

}  // namespace ilm
