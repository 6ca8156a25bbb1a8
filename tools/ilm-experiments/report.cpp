#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace ilm::experiments {
namespace {

/// The value of the first "key : value" line of /proc/cpuinfo whose key is `key`, or "".
std::string cpuinfo_value(const std::string& key) {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string name = line.substr(0, colon);
    while (!name.empty() && (name.back() == ' ' || name.back() == '\t')) name.pop_back();
    if (name == key) return colon + 2 <= line.size() ? line.substr(colon + 2) : "";
  }
  return "";
}

int cpuinfo_processors() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += line.rfind("processor", 0) == 0 ? 1 : 0;
  return n;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
  return text;
}

}  // namespace

void write_csv(const std::string& path, const std::vector<std::string>& header,
               const std::vector<std::vector<double>>& rows) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  for (std::size_t k = 0; k < header.size(); ++k) out << (k ? "," : "") << header[k];
  out << '\n';
  out.precision(9);
  for (const auto& row : rows) {
    for (std::size_t k = 0; k < row.size(); ++k) out << (k ? "," : "") << row[k];
    out << '\n';
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string number(double value, int digits) {
  if (!std::isfinite(value)) return "n/a";
  char text[64];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  return text;
}

std::string percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f %%", 100.0 * fraction);
  return text;
}

std::string markdown_table(const std::vector<std::string>& header,
                           const std::vector<std::vector<std::string>>& rows) {
  std::ostringstream out;
  const auto line = [&](const std::vector<std::string>& cells) {
    out << '|';
    for (const auto& c : cells) out << ' ' << c << " |";
    out << '\n';
  };
  line(header);
  out << '|';
  for (std::size_t k = 0; k < header.size(); ++k) out << "---|";
  out << '\n';
  for (const auto& r : rows) line(r);
  return out.str();
}

nlohmann::json machine_info() {
  std::string model = cpuinfo_value("model name");
  if (model.empty()) model = "unknown (no model name in /proc/cpuinfo)";
  std::ifstream loadavg("/proc/loadavg");
  double load = 0.0;
  loadavg >> load;
  nlohmann::json j = {{"cpu_model", model},
                      {"load_average_1min_at_start", load},
                      {"cores", static_cast<int>(std::thread::hardware_concurrency())},
                      {"processors_in_cpuinfo", cpuinfo_processors()},
                      {"compiler", std::string("g++ ") + __VERSION__},
                      {"date", utc_now()}};
#ifdef NDEBUG
  j["build"] = "Release (NDEBUG)";
#else
  j["build"] = "not optimized for timing (NDEBUG unset)";
#endif
  return j;
}

std::string render_report(const Options& options, const nlohmann::json& machine,
                          const std::vector<ReportEntry>& entries, double total_seconds) {
  std::ostringstream out;
  out << "# ILM experiments: the paper's experiments on this implementation\n\n"
      << "Written by `ilm-experiments" << (options.quick ? " --quick" : "") << " --seed " << options.seed
      << "` (tools/ilm-experiments) on " << machine.value("date", "") << " in " << number(total_seconds, 3)
      << " s. Paper: Hou et al., *Fast and Robust Localization for Humanoid Soccer Robot via Iterative "
         "Landmark Matching*; its times were measured on an Intel Core i7-13650HX laptop, most likely in "
         "Python (its 0.9 ms per frame is the order a Python reference needs), ours in C++.\n\n";
  out << markdown_table({"machine", "value"},
                        {{"CPU model (/proc/cpuinfo)", machine.value("cpu_model", "")},
                         {"cores", std::to_string(machine.value("cores", 0))},
                         {"compiler", machine.value("compiler", "")},
                         {"build", machine.value("build", "")},
                         {"load average (1 min) at start",
                          number(machine.value("load_average_1min_at_start", 0.0), 3) +
                              " (other work on the machine inflates means and p99 more than medians)"},
                         {"sample counts", options.quick ? "reduced (--quick)" : "full"}})
      << '\n';
  out << markdown_table({"experiment", "paper section", "time [s]"}, [&] {
    std::vector<std::vector<std::string>> rows;
    for (const auto& e : entries)
      rows.push_back(
          {e.experiment->title, e.experiment->section, e.experiment->run ? number(e.seconds, 3) : "pending"});
    return rows;
  }());
  int index = 1;
  for (const auto& e : entries) {
    out << "\n## " << index++ << ". " << e.experiment->title << " [" << e.experiment->section << "]\n\n";
    if (!e.experiment->run) {
      out << "**Pending.** " << e.experiment->pending_reason << "\n";
      continue;
    }
    out << e.body;
    if (!e.files.empty()) {
      out << "\nFiles:";
      for (const auto& f : e.files) out << " `" << f << '`';
      out << "\n";
      for (const auto& f : e.files)
        if (f.size() > 4 && f.compare(f.size() - 4, 4, ".png") == 0) out << "\n![" << f << "](" << f << ")\n";
    }
  }
  return out.str();
}

}  // namespace ilm::experiments
