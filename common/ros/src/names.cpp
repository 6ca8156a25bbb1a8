#include "ilm/ros/names.hpp"

#include <algorithm>
#include <cctype>

namespace ilm::ros {
namespace {

bool valid_token(std::string_view token) {
  if (token.empty() || std::isdigit(static_cast<unsigned char>(token.front()))) return false;
  for (const char c : token)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}

std::string_view trim_slashes(std::string_view text) {
  while (!text.empty() && text.front() == '/') text.remove_prefix(1);
  while (!text.empty() && text.back() == '/') text.remove_suffix(1);
  return text;
}

}  // namespace

std::optional<std::string> normalize_namespace(std::string_view ns) {
  if (!ns.empty() && ns.front() == '/') ns.remove_prefix(1);
  if (ns.empty()) return std::string();
  std::string out;
  std::size_t start = 0;
  while (start <= ns.size()) {
    const std::size_t end = std::min(ns.find('/', start), ns.size());
    const std::string_view token = ns.substr(start, end - start);
    if (!valid_token(token)) return std::nullopt;
    out += '/';
    out += token;
    start = end + 1;
  }
  return out;
}

std::string ros_topic(std::string_view ns, std::string_view topic) {
  return std::string(ns) + "/" + std::string(trim_slashes(topic));
}

std::string dds_topic(std::string_view ros_topic_name) {
  return "rt/" + std::string(trim_slashes(ros_topic_name));
}

std::string dds_type(std::string_view ros_type) {
  const std::size_t first = ros_type.find('/');
  if (first == std::string_view::npos || first == 0) return {};
  const std::size_t second = ros_type.find('/', first + 1);
  if (second == std::string_view::npos || ros_type.substr(first + 1, second - first - 1) != "msg") return {};
  const std::string_view name = ros_type.substr(second + 1);
  if (name.empty() || name.find('/') != std::string_view::npos) return {};
  return std::string(ros_type.substr(0, first)) + "::msg::dds_::" + std::string(name) + "_";
}

}  // namespace ilm::ros
