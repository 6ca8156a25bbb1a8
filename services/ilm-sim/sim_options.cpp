#include "sim_options.hpp"

#include "ilm/dds/participant.hpp"

namespace ilm {

void add_sim_options(CLI::App& cli, SimOptions& o) {
  o.profiles = dds::default_profiles_path();
  cli.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232))->envname("ILM_DDS_DOMAIN");
  cli.add_option("--dds-profiles", o.profiles, "Fast DDS XML profiles (default: loopback only)")
      ->envname("ILM_DDS_PROFILES");
  cli.add_option("--process-name", o.process_name, "name in health.process")->capture_default_str();
  o.settings.add_to(cli);
}

SimConfig resolve_sim_config(const SimOptions& options) {
  return options.settings.resolve();
}

}  // namespace ilm
