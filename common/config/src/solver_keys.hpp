#pragma once
// Private to ilm_config: the solver's top-level keys, shared by load_solver_config and
// load_localizer_config (which reads the same file plus its global/tracker/ekf sections).

#include "ilm/core/estimation/ilm_config.hpp"
#include "yaml_reader.hpp"

namespace ilm::config_detail {

/// Reads the IlmConfig keys of the top-level map (rejecting unknown keys).
void read_solver_keys(const YamlMap& map, IlmConfig& out);
/// Checks between solver keys.
void check_solver_consistency(const YamlMap& map, const IlmConfig& config);

}  // namespace ilm::config_detail
