#pragma once
// The experiments of ilm-experiments (the paper's "Data Association", "Pose Estimation",
// "Iterative Landmark Matching", "ILM vs ICP", "Simulation" and "Field Test" sections). Each experiment is
// one function registered in experiments() (registry.cpp); it writes its figures and CSV files into the
// output folder and returns its part of results.json and its section of REPORT.md.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ilm/core/model/field_map.hpp"

namespace ilm::experiments {

struct Options {
  bool quick = false;  ///< reduced sample counts (well under a minute in all)
  unsigned seed = 1;   ///< every experiment derives its generator from this
  std::string out;     ///< output folder
};

/// What every experiment gets: the options, the AdultSize map, the output folder.
struct Context {
  Options options;
  FieldMap map;

  std::string path(const std::string& file_name) const { return options.out + "/" + file_name; }
  /// The sample count of the full run or of --quick.
  int count(int full, int quick) const { return options.quick ? quick : full; }
  /// A seed per experiment, so that running one experiment alone gives the same numbers.
  unsigned seed_for(unsigned experiment) const { return options.seed * 1000u + experiment; }
};

struct ExperimentOutput {
  nlohmann::json results;          ///< merged into results.json at the top level
  std::string report;              ///< Markdown section body for REPORT.md
  std::vector<std::string> files;  ///< files written into the output folder
};

using ExperimentFunction = ExperimentOutput (*)(const Context&);

struct Experiment {
  std::string key;                   ///< for --only, e.g. "assignment"
  std::string title;                 ///< REPORT.md heading
  std::string section;               ///< the paper's section
  ExperimentFunction run = nullptr;  ///< nullptr: pending (listed in the report, not run)
  std::string pending_reason;
};

/// Experiments 1-7 in the paper's order (an entry with run == nullptr would be listed as pending).
const std::vector<Experiment>& experiments();

ExperimentOutput run_assignment_timing(const Context& context);     // 1, exp1_assignment.cpp
ExperimentOutput run_pose_estimation(const Context& context);       // 2, exp2_pose_estimation.cpp
ExperimentOutput run_ilm_frame_time(const Context& context);        // 3, exp3_ilm_time.cpp
ExperimentOutput run_heat_maps(const Context& context);             // 4, exp4_heat_maps.cpp
ExperimentOutput run_field_matching_rates(const Context& context);  // 5, exp5_field_rates.cpp
ExperimentOutput run_simulation(const Context& context);            // 6, exp6_simulation.cpp
ExperimentOutput run_field_test(const Context& context);            // 7, exp7_field_test*.cpp

}  // namespace ilm::experiments
