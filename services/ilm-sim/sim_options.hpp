#pragma once
// ilm-sim's command line: one option per SimConfig key (frame_rate -> --frame-rate) and --config,
// beside the shared --domain, --dds-profiles and --process-name (ilm/dds/service.hpp). A value
// given on the command line overrides the --config file's.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "ilm/config/sim_config.hpp"

namespace ilm {

struct SimOptions {
  std::string config_path;  ///< empty: built-in defaults
  SimConfig given;          ///< the values of the SimConfig options (meaningful where given)
  std::vector<std::function<void(SimConfig&)>> overrides;  ///< copy what was given into a config
};

/// Adds every option to `cli`, bound to `options` (which must outlive the parse).
void add_sim_options(CLI::App& cli, SimOptions& options);

/// After parsing: the --config file (or the defaults) with the command line's values on top,
/// validated. Throws ConfigError naming the file or the command line, and the key.
SimConfig resolve_sim_config(const SimOptions& options);

}  // namespace ilm
