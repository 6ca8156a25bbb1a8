#pragma once
// ilm-sim's own command line: --config and one option per SimConfig key (frame_rate ->
// --frame-rate; ilm/config/sim_command_line.hpp, which ilm-make-sample-log takes too), beside the
// shared --domain, --dds-profiles and --process-name (ilm/dds/service.hpp). A value given on the
// command line overrides the --config file's.

#include <CLI/CLI.hpp>

#include "ilm/config/sim_command_line.hpp"

namespace ilm {

struct SimOptions {
  SimCommandLine settings;  ///< --config and the SimConfig options, as ilm-make-sample-log's
};

/// Adds every option to `cli`, bound to `options` (which must outlive the parse).
void add_sim_options(CLI::App& cli, SimOptions& options);

/// After parsing: the --config file (or the defaults) with the command line's values on top,
/// validated. Throws ConfigError naming the file or the command line, and the key.
SimConfig resolve_sim_config(const SimOptions& options);

}  // namespace ilm
