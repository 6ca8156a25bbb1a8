#include "sim_resume.hpp"

#include <spdlog/fmt/fmt.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ilm/config/runtime_files.hpp"

namespace ilm {

bool write_resume_point(const std::string& path, const SimResumePoint& point, std::string& error) {
  nlohmann::json j;
  j["robot_id"] = point.robot_id;
  j["shape"] = point.shape;
  j["seed"] = point.seed;
  j["start_ns"] = point.start_ns;
  j["written_at"] = point.written_at;
  return write_file_atomically(path, j.dump() + "\n", error);
}

std::optional<SimResumePoint> load_resume_point(const std::string& path, const SimConfig& config,
                                                double max_age, double now, std::string& why) {
  why.clear();
  std::ifstream in(path);
  if (!in) return std::nullopt;  // no file: a first start
  SimResumePoint p;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    p.robot_id = j.at("robot_id").get<std::string>();
    p.shape = j.at("shape").get<std::string>();
    p.seed = j.at("seed").get<std::uint32_t>();
    p.start_ns = j.at("start_ns").get<std::int64_t>();
    p.written_at = j.at("written_at").get<double>();
  } catch (const std::exception& e) {
    why = fmt::format("{}: malformed resume point ({})", path, e.what());
    return std::nullopt;
  }
  if (p.robot_id != config.robot_id || p.shape != config.shape || p.seed != config.seed) {
    why = fmt::format("{}: another run's resume point ({}, {}, seed {})", path, p.robot_id, p.shape, p.seed);
    return std::nullopt;
  }
  const double age = now - p.written_at;
  const double start = static_cast<double>(p.start_ns) * 1e-9;
  if (!std::isfinite(age) || age > max_age || age < -1.0 || start > now) {
    why = fmt::format("{}: resume point {:.1f} s old (at most {:.1f} s is taken)", path, age, max_age);
    return std::nullopt;
  }
  return p;
}

}  // namespace ilm
