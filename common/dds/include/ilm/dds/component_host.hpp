#pragma once
// Several components (service.hpp's Component) in one process: ilm-node. What ROS 2 does with
// components loaded into one container, done here with the services' own applications:
//
//   ilm-node [--domain N] [--dds-profiles FILE] [--robot-id ID] [--duration S] [--process-name NAME]
//            [--components a,b,...] COMPONENT [its options] [COMPONENT [its options]]...
//
// Each component is named on the command line, alone or followed by its own options (exactly
// those of its executable, e.g. `fusion --config config/localizer/ilm.yaml`), or listed in
// --components with its defaults. The shared options are the node's: one domain, one participant
// file, one robot. Each component keeps its own --process-name (health.process), so the monitor
// and the operator tools see the same processes' health as from separate executables.
//
// One participant for all (ParticipantSlot): the components' endpoints match within it, and Fast
// DDS delivers between them intra-process (no transport, no receive thread, no acknowledgements;
// the writer's thread runs the reader's callback), while every topic still goes out over the
// participant's transport to the other processes, with the same QoS (docs/composition.md).
//
// The components are made on the main thread in the order given (a bad file of any of them fails
// the node before any DDS traffic) and each runs on a thread of its own; the first one to end
// (a signal, --duration, an error, the end of its work) ends them all, and the node exits 1 when
// any of them failed, so that a supervisor restarts the whole node.

#include <string>
#include <vector>

#include "ilm/dds/service.hpp"
#include "ilm/dds/shutdown.hpp"

namespace ilm::dds {

class ComponentHost {
 public:
  /// Construct first thing in main() (it blocks SIGINT/SIGTERM before any thread exists).
  /// `available`: the components the host can load, by their names.
  ComponentHost(std::string title, std::vector<Component> available);
  /// Parses the command line, makes the chosen components and runs them; the exit code.
  int run(int argc, char** argv);

 private:
  ShutdownSignal signals_;  // first: before any thread exists
  std::string title_;
  std::vector<Component> available_;
};

}  // namespace ilm::dds
