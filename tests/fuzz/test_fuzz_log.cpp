// The JSON-lines reader (ilm::recording::parse_line, what ilm-localize, ilm-log-player and the monitor's
// recordings go through) on mutated lines of tests/data/sample_log.jsonl: truncated and
// byte-damaged lines, numbers at double's edges and past them, values of the wrong type, unknown
// and missing keys, deep nesting, very long lines. A line either parses to a record whose numbers
// are all finite, is ignored as another record's shape, or is rejected with a reason; never a
// throw, a crash or a sanitizer report. Then ilm-localize reads a whole fuzzed log and must count
// exactly the lines the reader rejects.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_budget.hpp"
#include "ilm/recording/jsonl_log.hpp"
#include "mutate.hpp"

namespace ilm {
namespace {

using nlohmann::json;

std::vector<std::string> sample_lines() {
  std::ifstream in(std::string(ILM_SOURCE_DIR) + "/tests/data/sample_log.jsonl");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// Every value inside `j` (objects' members and arrays' items, `j` itself included).
void collect(json& j, std::vector<json*>& out) {
  out.push_back(&j);
  if (j.is_structured())
    for (auto& item : j) collect(item, out);
}

std::string nested(std::mt19937& rng) {
  // Now and then deep enough to overflow a recursive parser's stack under the sanitizer.
  const std::size_t depth = 1 + fuzz::pick(rng, fuzz::chance(rng, 0.1) ? 100000 : 2000);
  const bool arrays = fuzz::chance(rng, 0.5);
  std::string out;
  for (std::size_t k = 0; k < depth; ++k) out += arrays ? "[" : "{\"a\":";
  out += "1";
  if (fuzz::chance(rng, 0.8))  // balanced; otherwise cut, the parser meets the end inside
    for (std::size_t k = 0; k < depth; ++k) out += arrays ? "]" : "}";
  return out;
}

/// A spelling that replaces a value: wrong types, extreme numbers (NaN and infinity as JSON
/// cannot hold them), deep nesting, huge strings and arrays.
std::string replacement(std::mt19937& rng) {
  switch (fuzz::pick(rng, 6)) {
    case 0:
      return fuzz::pick_from(rng, fuzz::extreme_numbers());
    case 1:
      return fuzz::pick_from(
          rng, std::vector<std::string>{"null", "true", "false", "\"\"", "\"L\"", "\"x\"", "[]", "{}", "[1]",
                                        "{\"x\":1}", "\"goalpost\"", "\"\\u0000\""});
    case 2:
      return nested(rng);
    case 3:
      return "\"" + std::string(fuzz::pick(rng, fuzz::chance(rng, 0.1) ? 1 << 20 : 4096), 'L') + "\"";
    case 4: {  // a long array of plausible landmarks: a very long line
      std::string out = "[";
      for (std::size_t k = 0, n = fuzz::pick(rng, fuzz::chance(rng, 0.1) ? 20000 : 200); k < n; ++k)
        out += std::string(k == 0 ? "" : ",") + R"({"type":"T","x":1.5,"y":-2,"confidence":0.5})";
      return out + "]";
    }
    default:
      return std::to_string(std::uniform_real_distribution<double>(-1e6, 1e6)(rng));
  }
}

/// One structure-aware mutation of a valid line, sometimes followed by byte-level damage.
std::string mutate_line(std::mt19937& rng, const std::string& line) {
  json j = json::parse(line);
  std::vector<json*> values;
  collect(j, values);
  json& target = *values[fuzz::pick(rng, values.size())];
  std::string text;
  switch (fuzz::pick(rng, 5)) {
    case 0:
    case 1: {  // one value replaced by a raw spelling (a placeholder, then the text)
      target = "@@fuzz@@";
      text = j.dump();
      text.replace(text.find("\"@@fuzz@@\""), 10, replacement(rng));
      break;
    }
    case 2:  // a member removed (t, type, x, odometry, ...)
      if (target.is_object() && !target.empty()) {
        auto it = target.begin();
        std::advance(it, static_cast<long>(fuzz::pick(rng, target.size())));
        target.erase(it);
      }
      text = j.dump();
      break;
    case 3:  // an unknown member added, or a known one repeated with another value (last wins)
      if (target.is_object())
        target[fuzz::chance(rng, 0.5) ? "unknown" : "x"] =
            fuzz::chance(rng, 0.5) ? json(nullptr) : json(1e300);
      text = j.dump();
      text.insert(1, "\"t\":\"again\",");
      break;
    default:
      text = line;
      fuzz::mutate_bytes(rng, text);
  }
  if (fuzz::chance(rng, 0.3)) fuzz::mutate_bytes(rng, text);
  return text;
}

struct Tally {
  unsigned long long frames = 0, odometry = 0, ignored = 0, rejected = 0;
  std::string summary() const {
    std::ostringstream s;
    s << frames << " frames, " << odometry << " odometry, " << ignored << " ignored, " << rejected
      << " rejected";
    return s.str();
  }
};

/// parse_line on one line, with what a reader may rely on checked. False on a broken promise.
bool check_line(const std::string& line, Tally& tally, std::string& why) {
  recording::Record record;
  std::optional<std::string> error;
  try {
    error = recording::parse_line(line, record);
  } catch (const std::exception& e) {
    why = std::string("parse_line threw: ") + e.what();
    return false;
  }
  if (error) {
    ++tally.rejected;
    if (error->empty()) why = "rejected without a reason";
    return !error->empty();
  }
  switch (record.kind) {
    case recording::Record::Kind::Frame:
      ++tally.frames;
      if (!std::isfinite(record.frame.t)) why = "a frame with a non-finite t";
      for (const Observation& o : record.frame.landmarks)
        if (!std::isfinite(o.p_body.x()) || !std::isfinite(o.p_body.y()) || !std::isfinite(o.confidence))
          why = "a landmark with a non-finite number";
      if (record.frame.ground_truth && !record.frame.ground_truth->is_finite())
        why = "non-finite ground truth";
      break;
    case recording::Record::Kind::Odometry:
      ++tally.odometry;
      if (!std::isfinite(record.odometry.t) || !record.odometry.odometry.is_finite())
        why = "odometry with a non-finite number";
      break;
    case recording::Record::Kind::CameraFrame:  // a mutation that made a camera frame of a line
      ++tally.frames;
      if (!std::isfinite(record.camera_frame.t)) why = "a camera frame with a non-finite t";
      for (const camera::PixelDetection& d : record.camera_frame.frame.pixels)
        if (!d.pixel.allFinite() || !std::isfinite(d.confidence)) why = "a pixel with a non-finite number";
      break;
    case recording::Record::Kind::Ignored:
      ++tally.ignored;
  }
  return why.empty();
}

TEST(FuzzLog, MutatedLinesParseOrAreRejectedWithAReason) {
  const std::vector<std::string> lines = sample_lines();
  ASSERT_GT(lines.size(), 1000u);
  fuzz::Budget budget("log.parse_line", 5000, 4.0);
  Tally tally;
  while (budget.next()) {
    const std::string& original = lines[fuzz::pick(budget.rng(), lines.size())];
    const std::string line = mutate_line(budget.rng(), original);
    std::string why;
    ASSERT_TRUE(check_line(line, tally, why))
        << why << " at iteration " << budget.done() << " (seed " << budget.seed() << "), line of "
        << line.size() << " bytes: " << line.substr(0, 300);
  }
  budget.report(tally.summary());
  // Both outcomes occur, or the mutations missed the reader: most damage is rejected, some is
  // harmless (an unknown key, a plausible number), some makes a line of another shape.
  EXPECT_GT(tally.rejected, budget.done() / 4);
  EXPECT_GT(tally.frames + tally.odometry, budget.done() / 20);
}

/// The time of `line` when it is a frame or an odometry sample, else nullopt.
std::optional<double> record_time(const std::string& line) {
  recording::Record record;
  if (recording::parse_line(line, record) || record.kind == recording::Record::Kind::Ignored)
    return std::nullopt;
  if (record.kind == recording::Record::Kind::CameraFrame) return record.camera_frame.t;
  return record.kind == recording::Record::Kind::Frame ? record.frame.t : record.odometry.t;
}

/// Runs ilm-localize on `log` under a time limit; its exit status (124: the limit) and standard error.
std::pair<int, std::string> run_localize(const std::filesystem::path& log, int seconds) {
  const std::filesystem::path dir = log.parent_path();
  const std::string command = "timeout " + std::to_string(seconds) + " " + ILM_LOCALIZE_BINARY + " " +
                              log.string() + " > " + (dir / "out.jsonl").string() + " 2> " +
                              (dir / "err.txt").string();
  const int status = std::system(command.c_str());
  std::ifstream err(dir / "err.txt");
  std::stringstream text;
  text << err.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

std::filesystem::path work_dir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ilm_fuzz_" + name + "_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

/// ilm-localize over a fuzzed log: it runs to the end, and its summary's "N malformed lines
/// skipped" is the number of lines the reader rejects (every reject counted, none fatal).
TEST(FuzzLog, IlmLocalizeCountsEveryMalformedLine) {
  const std::vector<std::string> lines = sample_lines();
  fuzz::Budget budget("log.ilm_localize", 2000, 5.0);
  const std::filesystem::path dir = work_dir("log");
  const std::filesystem::path log_path = dir / "fuzzed.jsonl";
  Tally tally;
  unsigned long long time_jumps = 0;
  {
    std::ofstream out(log_path, std::ios::binary);
    // Mutated lines among valid ones, in the log's order, so that the localizer tracks between them.
    for (std::size_t k = 0; budget.next(); k = (k + 1) % lines.size()) {
      std::string line = fuzz::chance(budget.rng(), 0.5) ? mutate_line(budget.rng(), lines[k]) : lines[k];
      for (char& c : line)
        if (c == '\n') c = ' ';  // one record per line, as the file is read back
      // Records far off the log's timeline stay in: the EKF bounds its prediction steps
      // (IlmLocalizeSurvivesAHugeTimeGap).
      if (const std::optional<double> t = record_time(line); t && std::abs(*t) > 1000.0) ++time_jumps;
      std::string why;
      ASSERT_TRUE(check_line(line, tally, why)) << why;
      out << line << '\n';
    }
  }
  budget.report(tally.summary() + " (" + std::to_string(time_jumps) +
                " records far off the timeline), written to " + log_path.string());
  const auto [status, text] = run_localize(log_path, 90);
  ASSERT_NE(status, 124) << "ilm-localize did not finish within 90 s on " << log_path;
  ASSERT_EQ(status, 0) << "ilm-localize failed on " << log_path << ":\n"
                       << text.substr(text.size() > 4000 ? text.size() - 4000 : 0);
  const std::string expected = std::to_string(tally.rejected) + " malformed lines skipped";
  EXPECT_NE(text.find(expected), std::string::npos) << "expected '" << expected << "' in the summary";
  std::filesystem::remove_all(dir);
}

/// What the fuzz found: after the EKF has a pose, one odometry sample stamped far ahead (a clock
/// jump, a corrupt stamp) made PoseEkf::predict loop over the gap in max_prediction_step steps;
/// from about 4.5e15 s on `dt -= h` no longer changed dt and the loop never ended.
TEST(FuzzLog, IlmLocalizeSurvivesAHugeTimeGap) {
  const std::vector<std::string> lines = sample_lines();
  const std::filesystem::path dir = work_dir("gap");
  {
    std::ofstream out(dir / "gap.jsonl");
    for (std::size_t k = 0; k < 40; ++k) out << lines[k] << '\n';  // seven frames: localized, EKF set
    out << R"({"t": 1e17, "odometry": {"v_forward": 0.1, "v_side": 0.0, "yaw_rate": 0.0}})" << '\n';
  }
  const auto [status, text] = run_localize(dir / "gap.jsonl", 20);
  EXPECT_EQ(status, 0) << (status == 124 ? "ilm-localize hangs on a time gap of 1e17 s" : text);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ilm
