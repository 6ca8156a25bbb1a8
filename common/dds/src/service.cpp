#include "ilm/dds/service.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <exception>

namespace ilm::dds {

void add_domain_options(CLI::App& cli, int& domain, std::string& profiles, const std::string& profiles_help) {
  cli.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->envname("ILM_DDS_DOMAIN");
  cli.add_option("--dds-profiles", profiles, profiles_help)->envname("ILM_DDS_PROFILES");
}

CLI::Option* add_robot_option(CLI::App& cli, std::string& robot_id, const std::string& help) {
  return cli.add_option("--robot-id", robot_id, help)->envname("ILM_ROBOT_ID");
}

CLI::Option* add_duration_option(CLI::App& cli, double& duration) {
  return cli.add_option("--duration", duration, "stop after S seconds (0: run until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
}

CLI::Option* add_process_name_option(CLI::App& cli, std::string& process_name) {
  return cli.add_option("--process-name", process_name, "name in health.process (one per robot)")
      ->capture_default_str();
}

void ServiceApplication::run(ShutdownSignal& shutdown, double duration) {
  using Clock = std::chrono::steady_clock;
  start(shutdown);
  if (shutdown.requested()) return;
  const auto begin = Clock::now();
  publish_health();
  auto next_health = begin + std::chrono::seconds(1);
  while (!shutdown.wait_for(tick_period())) {
    if (!tick()) return;
    if (const auto now = Clock::now(); now >= next_health) {
      publish_health();
      // Once a second from the last one when the process was stalled, not a burst of the missed
      // ones: the writer keeps one sample per process, so a burst loses samples at the readers.
      next_health = std::max(next_health + std::chrono::seconds(1), now + std::chrono::milliseconds(500));
    }
    if (duration > 0.0 && Clock::now() - begin >= std::chrono::duration<double>(duration)) return;
  }
}

Participant& ParticipantSlot::get() {
  if (!participant_) participant_.emplace(domain_, profiles_, name_);
  return *participant_;
}

ServiceContext::ServiceContext(const ServiceOptions& options)
    : options_(options),
      own_(std::in_place, options.domain, options.profiles, options.process_name),
      slot_(&*own_) {}

ServiceContext::ServiceContext(const ServiceOptions& options, ParticipantSlot& shared)
    : options_(options), slot_(&shared) {}

Service::Service(const ServiceSpec& spec, ServiceOptions defaults)
    : options_(std::move(defaults)), cli_(spec.title) {
  add_domain_options(cli_, options_.domain, options_.profiles);
  if (!spec.robot_help.empty()) add_robot_option(cli_, options_.robot_id, spec.robot_help);
  if (spec.process_name_option) add_process_name_option(cli_, options_.process_name);
  if (spec.duration_option) add_duration_option(cli_, options_.duration);
}

int Service::run(int argc, char** argv, const ServiceFactory& make) {
  try {
    cli_.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli_.exit(e);
  }
  spdlog::set_default_logger(spdlog::stderr_color_mt(options_.process_name));
  try {
    ServiceContext context(options_);  // holds the participant: deleted after the application
    const std::unique_ptr<ServiceApplication> app = make(context);
    app->run(shutdown_, options_.duration);
    app->stop();
    return kExitOk;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitError;
  }
}

int run_component(int argc, char** argv, const Component& component) {
  ServiceOptions defaults;
  defaults.process_name = component.process_name;
  Service service(component.spec, defaults);
  const ServiceFactory make = component.declare(service.cli());
  return service.run(argc, argv, make);
}

}  // namespace ilm::dds
