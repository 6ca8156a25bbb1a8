#pragma once
// Whether a process runs secured, and as which team member. Like the addresses
// (host_network.hpp), the switch and the identity come from the environment, which ilm-launch sets
// from a deployment's `security:` section, so that no service needs options of its own:
//
//   ILM_DDS_SECURITY_DIR     the team's files, as deploy/security/make-certs.sh writes them; unset
//                            or empty: no DDS-Security (the plain simulator's default)
//   ILM_DDS_SECURITY_MEMBER  the member whose identity and permissions this process uses
//   ILM_DDS_SECURITY_SCOPE   team (default: team/* topics protected) or all (every topic)
//   ILM_TEAM                 the team; with scope all every endpoint is in its partition
//                            "team_<team>", the only one the permissions grant

#include <optional>
#include <string>

namespace ilm::dds {

struct SecuritySettings {
  std::string dir;
  std::string member;
  bool all_topics = false;
  std::string team;  ///< needed with all_topics
};

/// Parses the values (dir empty: nothing). Throws std::invalid_argument naming the variable: a dir
/// without a member, an unknown scope, scope all without a team.
std::optional<SecuritySettings> parse_security_settings(const std::string& dir, const std::string& member,
                                                        const std::string& scope, const std::string& team);

/// The same from the environment variables above.
std::optional<SecuritySettings> security_from_environment();

}  // namespace ilm::dds
