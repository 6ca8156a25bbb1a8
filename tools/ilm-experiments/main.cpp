// ilm-experiments: reruns the paper's experiments 1-7 on this implementation and writes figures
// (PNG), the data behind them (CSV), results.json and REPORT.md into --out.
//
//   ilm-experiments --out DIR [--quick] [--seed S] [--only KEY,KEY,...]
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "experiment.hpp"
#include "report.hpp"

namespace {

using namespace ilm::experiments;

std::set<std::string> split_keys(const std::string& text) {
  std::set<std::string> keys;
  std::stringstream in(text);
  std::string key;
  while (std::getline(in, key, ','))
    if (!key.empty()) keys.insert(key);
  return keys;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

/// Runs the selected experiments; pending ones are listed only.
std::vector<ReportEntry> run_all(const Context& context, const std::set<std::string>& only,
                                 nlohmann::json& results) {
  std::vector<ReportEntry> entries;
  const auto& list = experiments();
  for (std::size_t k = 0; k < list.size(); ++k) {
    const Experiment& e = list[k];
    if (!only.empty() && !only.count(e.key)) continue;
    ReportEntry entry{&e, "", 0.0, {}};
    if (e.run) {
      spdlog::info("[{}/{}] {} ({})", k + 1, list.size(), e.title, e.section);
      const auto start = std::chrono::steady_clock::now();
      ExperimentOutput output = e.run(context);
      entry.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      spdlog::info("      done in {:.2f} s", entry.seconds);
      entry.body = std::move(output.report);
      entry.files = std::move(output.files);
      results.merge_patch(output.results);
      results["experiments"][e.key] = {
          {"title", e.title}, {"seconds", entry.seconds}, {"files", entry.files}};
    } else {
      results["experiments"][e.key] = {{"title", e.title}, {"pending", e.pending_reason}};
    }
    entries.push_back(std::move(entry));
  }
  return entries;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Reruns the ILM paper's experiments 1-7 and writes figures, CSV, results.json, REPORT.md."};
  Options options;
  std::string only_text;
  app.add_option("--out", options.out, "output folder (created)")->required();
  app.add_flag("--quick", options.quick, "reduced sample counts (well under a minute)");
  app.add_option("--seed", options.seed, "random seed of every experiment");
  app.add_option("--only", only_text,
                 "comma-separated experiment keys (assignment, pose_estimation, ilm_time, "
                 "heat_maps, field_rates, simulation, amcl)");
  CLI11_PARSE(app, argc, argv);
  // Progress and messages go to stderr: stdout stays free for the caller.
  spdlog::set_default_logger(spdlog::stderr_color_mt("ilm-experiments"));
  spdlog::set_pattern("[ilm-experiments] %v");
  try {
    const std::set<std::string> only = split_keys(only_text);
    for (const auto& key : only) {
      bool known = false;
      for (const auto& e : experiments()) known = known || e.key == key;
      if (!known) throw std::invalid_argument("unknown experiment '" + key + "' in --only");
    }
    std::filesystem::create_directories(options.out);
    const Context context{options, ilm::FieldMap::from_dimensions(ilm::FieldDimensions::adult_size())};
    const auto start = std::chrono::steady_clock::now();
    nlohmann::json results = {{"seed", options.seed}, {"quick", options.quick}, {"machine", machine_info()}};
    const std::vector<ReportEntry> entries = run_all(context, only, results);
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    results["total_seconds"] = total;
    write_text(context.path("results.json"), results.dump(2) + "\n");
    write_text(context.path("REPORT.md"), render_report(options, results["machine"], entries, total));
    spdlog::info("wrote {} (results.json, REPORT.md, figures and CSV) in {:.1f} s", options.out, total);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
