#pragma once
// The skeleton every service process shares, in the manner of Fast DDS's example Applications:
// main() declares the service's own options and says how to make its application; run_service()
// does the rest the same way in every process. docs/services-skeleton.md walks through a new one.
//
//   - the shared command line: --domain (ILM_DDS_DOMAIN), --dds-profiles (ILM_DDS_PROFILES),
//     --robot-id (ILM_ROBOT_ID), --process-name, --duration;
//   - SIGINT / SIGTERM blocked before any thread exists and waited for (shutdown.hpp);
//   - the default logger named after the process (stderr);
//   - the participant, created when the application first asks for it (after its own files are
//     loaded: a bad file fails before any DDS traffic), and deleted after the application;
//   - the run: ServiceApplication::run() (by default tick() every tick_period(), health every
//     second, until a signal, --duration or tick() says it is done), then stop();
//   - the exit codes (ExitCode).

#include <CLI/CLI.hpp>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "ilm/dds/participant.hpp"
#include "ilm/dds/shutdown.hpp"

namespace ilm::dds {

/// A service's exit status. A malformed command line exits with CLI11's code for the error (--help: 0).
enum ExitCode : int {
  kExitOk = 0,     ///< stopped by a signal, by --duration or at the end of its work
  kExitError = 1,  ///< an exception: a bad file or setting, a DDS entity that could not be made
};

/// The options every DDS process shares.
struct ServiceOptions {
  int domain = 0;
  std::string profiles = default_profiles_path();  ///< Fast DDS XML profiles
  std::string robot_id = "robot1";
  std::string process_name;  ///< health.process and the logger's name
  double duration = 0.0;     ///< [s] 0: until SIGINT/SIGTERM
};

/// --domain (0..232, ILM_DDS_DOMAIN) and --dds-profiles (ILM_DDS_PROFILES): what every DDS
/// process takes, tools included.
void add_domain_options(CLI::App& cli, int& domain, std::string& profiles,
                        const std::string& profiles_help = "Fast DDS XML profiles (default: loopback only)");
/// --robot-id (ILM_ROBOT_ID); `help` says what the process does with that robot's samples.
CLI::Option* add_robot_option(CLI::App& cli, std::string& robot_id, const std::string& help);
/// --duration [s], 0 (the default): until SIGINT/SIGTERM.
CLI::Option* add_duration_option(CLI::App& cli, double& duration);
/// --process-name: the name in health.process (one per robot).
CLI::Option* add_process_name_option(CLI::App& cli, std::string& process_name);

/// Which of the shared options a service declares, and the words of its --help.
struct ServiceSpec {
  std::string title;       ///< the first line of --help
  std::string robot_help;  ///< --robot-id; empty: the service declares none (it has its own)
  bool process_name_option = true;
  bool duration_option = true;
};

/// One service's node and its run. run_service() makes it, calls run() and then stop() on the
/// main thread; DDS callbacks run on Fast DDS's threads meanwhile.
class ServiceApplication {
 public:
  virtual ~ServiceApplication() = default;

  /// Until `shutdown` or `duration` [s] (0: no limit) ends it, or the application is done. The
  /// default: start(), then publish_health() at once and once a second and tick() every
  /// tick_period(), stopping on a signal, at the end of `duration` (counted from the end of
  /// start()) or when tick() returns false.
  virtual void run(ShutdownSignal& shutdown, double duration);
  /// After run(), also after a signal: the last health, the report, the summary line.
  virtual void stop() {}

 protected:
  /// Before the first tick; may wait, on `shutdown` (a signal then skips the ticks).
  virtual void start(ShutdownSignal& shutdown) { (void)shutdown; }
  virtual std::chrono::milliseconds tick_period() const { return std::chrono::seconds(1); }
  /// Periodic work; false: the application is done (a replay at its end).
  virtual bool tick() { return true; }
  /// The process's `health` (health_reporter.hpp), once a second from the start.
  virtual void publish_health() {}
};

/// The process's one participant, created when first asked for (Fast DDS 2.9 can deadlock
/// deleting several participants of one process: docs/composition.md). Components that share a
/// process share it, and with it Fast DDS's intra-process delivery between their endpoints.
class ParticipantSlot {
 public:
  ParticipantSlot(int domain, std::string profiles, std::string name)
      : domain_(domain), profiles_(std::move(profiles)), name_(std::move(name)) {}
  Participant& get();

 private:
  int domain_;
  std::string profiles_, name_;
  std::optional<Participant> participant_;
};

/// What an application is made from: the parsed options and the participant.
class ServiceContext {
 public:
  /// A participant of its own, named after options.process_name.
  explicit ServiceContext(const ServiceOptions& options);
  /// The participant of `shared` (one process of several components); it must outlive the context.
  ServiceContext(const ServiceOptions& options, ParticipantSlot& shared);
  ServiceContext(const ServiceContext&) = delete;
  ServiceContext& operator=(const ServiceContext&) = delete;
  const ServiceOptions& options() const { return options_; }
  /// The process's one participant, created on the first call.
  Participant& participant() { return slot_->get(); }

 private:
  const ServiceOptions& options_;
  std::optional<ParticipantSlot> own_;
  ParticipantSlot* slot_;
};

using ServiceFactory = std::function<std::unique_ptr<ServiceApplication>(ServiceContext&)>;

/// A service's application as a part that runs in a process of its own (run_component(): the
/// service's executable, e.g. ilm-fusion) or beside others in one process (component_host.hpp:
/// ilm-node), with the same options, health and behaviour either way.
struct Component {
  std::string name;          ///< its name in ilm-node's command line: perception, solver, fusion, ...
  ServiceSpec spec;          ///< --help's title and the shared options it takes
  std::string process_name;  ///< default --process-name (health.process, the logger)
  /// Adds the component's own options to `cli` and returns how to make its application once
  /// they are parsed (the returned factory owns the options' storage).
  std::function<ServiceFactory(CLI::App& cli)> declare;
};

/// A service's main(): construct it first thing (it blocks the signals before any thread exists),
/// add the service's own options to cli(), then return run(argc, argv, factory).
class Service {
 public:
  /// `defaults`: the shared options' defaults (the process name above all).
  Service(const ServiceSpec& spec, ServiceOptions defaults);
  CLI::App& cli() { return cli_; }
  /// The shared options; parsed once run() has begun (read them in the factory).
  const ServiceOptions& options() const { return options_; }
  /// Parses the command line, sets up logging, makes the application and runs it; the exit code.
  int run(int argc, char** argv, const ServiceFactory& make);

 private:
  ShutdownSignal shutdown_;  // first: before any thread exists
  ServiceOptions options_;
  CLI::App cli_;
};

/// The whole main() of a component's own executable; its exit code.
int run_component(int argc, char** argv, const Component& component);

}  // namespace ilm::dds
