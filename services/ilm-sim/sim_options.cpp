#include "sim_options.hpp"

namespace ilm {

void add_sim_options(CLI::App& cli, SimOptions& o) {
  o.settings.add_to(cli);
}

SimConfig resolve_sim_config(const SimOptions& options) {
  return options.settings.resolve();
}

}  // namespace ilm
