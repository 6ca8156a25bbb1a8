#pragma once
// The component of a solver, shared by ilm-solver and ilm-amcl so that both take the same command
// line and run the same way, alone or in ilm-node (README, "DDS services"):
//
//   <solver> [--domain N] [--robot-id ID] [--field FILE] [--config FILE] [--dds-profiles FILE]
//            [--solver-name NAME] [--process-name NAME] [--strength N] [--duration S]
//
// It is a component of the shared skeleton (ilm/dds/service.hpp): it adds the solver's options,
// loads the field and the localizer YAML, creates the algorithm and the solver node, and publishes
// `health` once a second until SIGINT/SIGTERM (or --duration). Errors are logged and exit 1.

#include <functional>
#include <memory>
#include <string>

#include "ilm/config/localizer_config.hpp"
#include "ilm/core/model/field_map.hpp"
#include "ilm/dds/participant.hpp"
#include "ilm/dds/service.hpp"
#include "solver_algorithm.hpp"
#include "solver_node.hpp"

namespace ilm {

/// What a solver's algorithm is made from, once the process has loaded and created it.
struct SolverSetup {
  dds::Participant& participant;  ///< for an algorithm with inputs of its own (aMCL's odometry)
  const FieldMap& map;            ///< outlives the algorithm
  const LocalizerConfig& config;
  const SolverIdentity& identity;  ///< as the command line set it
};

/// What differs between the two solver processes.
struct SolverProcess {
  std::string component_name;  ///< its name in ilm-node's command line
  std::string title;           ///< the first line of --help
  std::string config_help;     ///< --config: which part of the localizer YAML it reads
  std::string strength_help;   ///< --strength: names the other solver's default, to pick a rank
  SolverIdentity defaults;     ///< its solver name, process name and rank
  std::function<std::unique_ptr<SolverAlgorithm>(const SolverSetup&)> make_algorithm;
  /// The head of the start-up line: "<head> landmarks of 'robot1' on domain 7, ownership strength 1020".
  std::function<std::string(const LocalizerConfig&)> describe;
};

/// The solver as a component: its own executable runs it with dds::run_component().
dds::Component solver_component(const SolverProcess& process);

}  // namespace ilm
