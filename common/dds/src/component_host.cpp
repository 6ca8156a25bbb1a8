#include "ilm/dds/component_host.hpp"

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <memory>
#include <thread>

namespace ilm::dds {
namespace {

/// One component as the command line chose it.
struct Chosen {
  const Component* component = nullptr;
  ServiceOptions options;  ///< the node's, with the component's own --process-name
  ServiceFactory make;
  CLI::App* cli = nullptr;
};

// The component whose code runs on this thread: its factory, its run and its stop. The log lines
// then say whose they are ("[ilm-node/ilm-fusion]"); a DDS callback's lines, on Fast DDS's threads
// that every component shares, have the node's name alone.
thread_local const std::string* t_component = nullptr;

class ComponentFlag : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg&, const std::tm&, spdlog::memory_buf_t& dest) override {
    if (!t_component) return;
    dest.push_back('/');
    dest.append(t_component->data(), t_component->data() + t_component->size());
  }
  std::unique_ptr<custom_flag_formatter> clone() const override { return std::make_unique<ComponentFlag>(); }
};

/// Marks the thread as running `name`'s code for its lifetime.
class ComponentTag {
 public:
  explicit ComponentTag(const std::string& name) : previous_(t_component) { t_component = &name; }
  ~ComponentTag() { t_component = previous_; }
  ComponentTag(const ComponentTag&) = delete;
  ComponentTag& operator=(const ComponentTag&) = delete;

 private:
  const std::string* previous_;
};

std::string names_of(const std::vector<Component>& components) {
  std::string out;
  for (const Component& c : components) out += (out.empty() ? "" : ", ") + c.name;
  return out;
}

}  // namespace

ComponentHost::ComponentHost(std::string title, std::vector<Component> available)
    : title_(std::move(title)), available_(std::move(available)) {}

int ComponentHost::run(int argc, char** argv) {
  ServiceOptions node;
  node.process_name = "ilm-node";
  CLI::App cli(title_);
  add_domain_options(cli, node.domain, node.profiles);
  add_robot_option(cli, node.robot_id, "robot whose samples every component handles");
  add_process_name_option(cli, node.process_name)->description("the node's DDS participant name");
  add_duration_option(cli, node.duration);
  std::vector<std::string> listed;
  cli.add_option("--components", listed,
                 "components to run with their defaults, e.g. perception,solver,fusion (one of: " +
                     names_of(available_) + "); a component named as a subcommand runs too")
      ->delimiter(',');
  cli.footer(
      "Each COMPONENT takes its executable's own options, e.g.\n  ilm-node --robot-id robot1 "
      "fusion --config config/localizer/ilm.yaml solver --config config/localizer/ilm.yaml "
      "perception");

  std::vector<Chosen> all(available_.size());
  for (std::size_t i = 0; i < available_.size(); ++i) {
    Chosen& chosen = all[i];
    chosen.component = &available_[i];
    chosen.options.process_name = available_[i].process_name;
    chosen.cli = cli.add_subcommand(available_[i].name, available_[i].spec.title);
    // The node's options (--domain, --robot-id, ...) may also come after a component's.
    chosen.cli->fallthrough();
    chosen.cli->footer("");  // the node's example is not the component's
    add_process_name_option(*chosen.cli, chosen.options.process_name);
    chosen.make = available_[i].declare(*chosen.cli);
  }
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e);
  }
  spdlog::set_default_logger(spdlog::stderr_color_mt(node.process_name));
  auto formatter = std::make_unique<spdlog::pattern_formatter>();
  formatter->add_flag<ComponentFlag>('*').set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%n%*] [%^%l%$] %v");
  spdlog::default_logger()->set_formatter(std::move(formatter));

  // The order: --components first, then the subcommands as they came.
  std::vector<Chosen*> order;
  auto choose = [&](Chosen& chosen) {
    if (std::find(order.begin(), order.end(), &chosen) != order.end()) return false;
    order.push_back(&chosen);
    return true;
  };
  for (const std::string& name : listed) {
    auto it =
        std::find_if(all.begin(), all.end(), [&](const Chosen& c) { return c.component->name == name; });
    if (it == all.end()) {
      spdlog::error("--components: no component '{}' (this node has {})", name, names_of(available_));
      return kExitError;
    }
    if (!choose(*it)) {
      spdlog::error("--components: '{}' is listed twice (one instance of each component per node)", name);
      return kExitError;
    }
  }
  for (CLI::App* sub : cli.get_subcommands())
    for (Chosen& chosen : all)
      if (chosen.cli == sub) choose(chosen);
  if (order.empty()) {
    spdlog::error("no component chosen: name them (one of: {}) or list them in --components",
                  names_of(available_));
    return kExitError;
  }

  ParticipantSlot participant(node.domain, node.profiles, node.process_name);
  std::vector<std::unique_ptr<ServiceContext>> contexts;
  std::vector<std::unique_ptr<ServiceApplication>> apps;
  // The applications before the contexts and the participant they use, the last made first.
  auto destroy = [&] {
    while (!apps.empty()) apps.pop_back();
    contexts.clear();
  };
  for (Chosen* chosen : order) {
    ServiceOptions& options = chosen->options;
    const std::string process_name = options.process_name;
    options = node;
    options.process_name = process_name;
    try {
      const ComponentTag tag(options.process_name);
      contexts.push_back(std::make_unique<ServiceContext>(options, participant));
      apps.push_back(chosen->make(*contexts.back()));
    } catch (const std::exception& e) {
      spdlog::error("component {}: {}", chosen->component->name, e.what());
      destroy();
      return kExitError;
    }
  }
  std::string names;
  for (const Chosen* chosen : order) names += (names.empty() ? "" : ", ") + chosen->options.process_name;
  spdlog::info("running {} in one process on domain {}", names, node.domain);

  ShutdownSignal stop{ShutdownSignal::Manual{}};
  std::atomic<bool> failed{false};
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < apps.size(); ++i)
    threads.emplace_back([&, i] {
      const ComponentTag tag(order[i]->options.process_name);
      try {
        apps[i]->run(stop, node.duration);
      } catch (const std::exception& e) {
        spdlog::error("{}: {}", order[i]->options.process_name, e.what());
        failed = true;
      }
      stop.request();  // one component's end is the node's: a supervisor restarts it whole
    });
  while (!signals_.wait_for(std::chrono::milliseconds(100)) && !stop.requested()) {
  }
  stop.request();
  for (std::thread& thread : threads) thread.join();
  for (std::size_t i = 0; i < apps.size(); ++i) {
    const ComponentTag tag(order[i]->options.process_name);
    try {
      apps[i]->stop();
    } catch (const std::exception& e) {
      spdlog::error("{}: {}", order[i]->options.process_name, e.what());
      failed = true;
    }
  }
  destroy();
  return failed ? kExitError : kExitOk;
}

}  // namespace ilm::dds
