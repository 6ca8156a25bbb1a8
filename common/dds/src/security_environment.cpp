#include "ilm/dds/security_environment.hpp"

#include <cstdlib>
#include <stdexcept>

namespace ilm::dds {

std::optional<SecuritySettings> parse_security_settings(const std::string& dir, const std::string& member,
                                                        const std::string& scope, const std::string& team) {
  if (dir.empty()) return std::nullopt;
  SecuritySettings settings;
  settings.dir = dir;
  settings.member = member;
  settings.team = team;
  if (member.empty())
    throw std::invalid_argument("ILM_DDS_SECURITY_DIR is set (" + dir +
                                ") but ILM_DDS_SECURITY_MEMBER is not: which member's identity to use?");
  if (scope == "all")
    settings.all_topics = true;
  else if (!scope.empty() && scope != "team")
    throw std::invalid_argument("ILM_DDS_SECURITY_SCOPE='" + scope + "': expected team or all");
  if (settings.all_topics && team.empty())
    throw std::invalid_argument(
        "ILM_DDS_SECURITY_SCOPE=all needs ILM_TEAM (the partition the permissions grant)");
  return settings;
}

std::optional<SecuritySettings> security_from_environment() {
  auto value = [](const char* name) {
    const char* text = std::getenv(name);
    return std::string(text ? text : "");
  };
  return parse_security_settings(value("ILM_DDS_SECURITY_DIR"), value("ILM_DDS_SECURITY_MEMBER"),
                                 value("ILM_DDS_SECURITY_SCOPE"), value("ILM_TEAM"));
}

}  // namespace ilm::dds
