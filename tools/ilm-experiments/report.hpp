#pragma once
// Writing the experiments' data: CSV files, Markdown tables and REPORT.md with the machine it ran
// on (paper: "All computations were performed on ... an Intel Core i7-13650HX").

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiment.hpp"

namespace ilm::experiments {

/// A CSV file: one header row, then one row of numbers per entry. Throws when it cannot write.
void write_csv(const std::string& path, const std::vector<std::string>& header,
               const std::vector<std::vector<double>>& rows);

/// `value` with `digits` significant digits ("0.0537", "86.67").
std::string number(double value, int digits = 4);
/// `value` as a percentage with two decimals ("86.67 %").
std::string percent(double fraction);

/// A Markdown table.
std::string markdown_table(const std::vector<std::string>& header,
                           const std::vector<std::vector<std::string>>& rows);

/// CPU model (/proc/cpuinfo), core count, compiler, build type, date.
nlohmann::json machine_info();

/// One experiment as the report shows it.
struct ReportEntry {
  const Experiment* experiment = nullptr;
  std::string body;      ///< ExperimentOutput::report (empty for a pending experiment)
  double seconds = 0.0;  ///< wall time of the experiment
  std::vector<std::string> files;
};

/// REPORT.md: how it was run, on what machine, then one section per experiment.
std::string render_report(const Options& options, const nlohmann::json& machine,
                          const std::vector<ReportEntry>& entries, double total_seconds);

}  // namespace ilm::experiments
