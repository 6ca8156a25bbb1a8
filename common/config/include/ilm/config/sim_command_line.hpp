#pragma once
// SimConfig on the command line: one option per key (frame_rate -> --frame-rate), with the key's
// check, overriding the --config file's value where given. ilm-sim and ilm-make-sample-log both
// take these, so the same options mean the same simulated robot live and offline.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "ilm/config/sim_config.hpp"

namespace ilm {

class SimCommandLine {
 public:
  SimCommandLine() = default;
  SimCommandLine(const SimCommandLine&) = delete;  // the parser writes into this object
  SimCommandLine& operator=(const SimCommandLine&) = delete;

  /// Adds --config FILE and one option per SimConfig key to `cli`; this object must outlive the
  /// parse (the options write into it).
  void add_to(CLI::App& cli);
  /// After parsing: the --config file (or the defaults) with the command line's values on top,
  /// validated. Throws ConfigError naming the file or the command line, and the key.
  SimConfig resolve() const;
  const std::string& config_path() const { return config_path_; }

 private:
  template <class T>
  CLI::Option* add_setting(CLI::App& cli, const std::string& name, T SimConfig::*member,
                           const std::string& help);

  std::string config_path_;  ///< empty: built-in defaults
  SimConfig given_;          ///< the values of the options (meaningful where given)
  std::vector<std::function<void(SimConfig&)>> overrides_;  ///< copy what was given into a config
};

}  // namespace ilm
