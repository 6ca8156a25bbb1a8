// Every YAML loader of common/config on mutated copies of the shipped files under config/: field
// files (load_field_map, with the venue's base chain), the localizer file (load_localizer_config,
// load_solver_config), the services' files (load_perception_config, load_sim_config) and the
// deployments (load_deploy_config). Mutations are structure-aware (a value replaced by an extreme
// number, another type, a huge string, deep nesting; a key removed, added or repeated) and
// byte-level (truncation, flipped and inserted bytes, stray YAML syntax). Each load either returns
// or throws ilm::ConfigError whose message starts with the file it concerns: never another
// exception type, a crash, a sanitizer report or a hang.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_budget.hpp"
#include "ilm/config/deploy_config.hpp"
#include "ilm/config/field_config.hpp"
#include "ilm/config/localizer_config.hpp"
#include "ilm/config/perception_config.hpp"
#include "ilm/config/sim_config.hpp"
#include "ilm/config/solver_config.hpp"
#include "mutate.hpp"

namespace ilm {
namespace {

namespace fs = std::filesystem;

struct Loader {
  std::string name;
  std::string folder;  ///< under config/: every .yaml there is a seed file
  std::function<void(const std::string&)> load;
};

const std::vector<Loader>& loaders() {
  static const std::vector<Loader> all = {
      {"field", "field", [](const std::string& p) { (void)load_field_map(p); }},
      {"localizer", "localizer", [](const std::string& p) { (void)load_localizer_config(p); }},
      {"solver", "localizer", [](const std::string& p) { (void)load_solver_config(p); }},
      {"perception", "services", [](const std::string& p) { (void)load_perception_config(p); }},
      {"sim", "services", [](const std::string& p) { (void)load_sim_config(p); }},
      {"deploy", "deploy", [](const std::string& p) { (void)load_deploy_config(p); }},
  };
  return all;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Every map value and sequence item under `node` (the node itself included).
void collect(YAML::Node node, std::vector<YAML::Node>& out) {
  out.push_back(node);
  if (node.IsMap())
    for (auto entry : node) collect(entry.second, out);
  else if (node.IsSequence())
    for (auto item : node) collect(item, out);
}

constexpr const char* kPlaceholder = "fuzzplaceholder";

std::string raw_value(std::mt19937& rng) {
  switch (fuzz::pick(rng, 5)) {
    case 0:
    case 1:
      return fuzz::pick_from(rng, fuzz::extreme_numbers());
    case 2:
      return fuzz::pick_from(
          rng, std::vector<std::string>{"~", "null", "''", "\"\"", "true", "no", "[]", "{}", "[1, 2]",
                                        "{x: 1}", "\"14\"", "'0.5'", "!!str 3", "!!binary AAAA",
                                        "*undefined_alias", "&a 1", "|\n  x"});
    case 3: {  // deep flow nesting (yaml-cpp guards its recursion; the test makes sure)
      const std::size_t depth = 1 + fuzz::pick(rng, 5000);
      return std::string(depth, '[') + "1" + std::string(fuzz::chance(rng, 0.8) ? depth : 0, ']');
    }
    default:
      return std::string(fuzz::pick(rng, fuzz::chance(rng, 0.1) ? 1 << 20 : 4096), 'x');
  }
}

/// One structure-aware mutation of the parsed file, written back as YAML; or byte damage.
std::string mutate_yaml(std::mt19937& rng, const std::string& text, const std::vector<std::string>& keys) {
  std::string out;
  if (fuzz::chance(rng, 0.65)) {
    YAML::Node root = YAML::Load(text);
    std::vector<YAML::Node> nodes;
    collect(root, nodes);
    YAML::Node target = nodes[fuzz::pick(rng, nodes.size())];
    bool placeholder = false;
    switch (fuzz::pick(rng, 4)) {
      case 0:
      case 1:
        target = kPlaceholder;  // replaced by a raw spelling once emitted
        placeholder = true;
        break;
      case 2:  // a key removed
        if (target.IsMap() && target.size() > 0) {
          auto it = target.begin();
          std::advance(it, static_cast<long>(fuzz::pick(rng, target.size())));
          target.remove(it->first.Scalar());
        }
        break;
      default:  // a key of some file added here (known elsewhere, or misspelt), with any value
        if (target.IsMap() || target.IsNull()) {
          std::string key = keys.empty() ? "unknown" : fuzz::pick_from(rng, keys);
          if (fuzz::chance(rng, 0.3)) fuzz::mutate_bytes(rng, key);
          target[key] = kPlaceholder;
          placeholder = true;
        }
    }
    YAML::Emitter emitter;
    emitter << root;
    out = emitter.c_str();
    if (placeholder) {
      const std::size_t at = out.find(kPlaceholder);
      if (at != std::string::npos) out.replace(at, std::string(kPlaceholder).size(), raw_value(rng));
    }
  } else {
    out = text;
    if (fuzz::chance(rng, 0.2)) {  // a whole line repeated: duplicate keys
      const std::size_t at = out.find('\n', fuzz::pick(rng, out.size()));
      if (at != std::string::npos) {
        const std::size_t end = out.find('\n', at + 1);
        out.insert(at + 1, out.substr(at + 1, end == std::string::npos ? std::string::npos : end - at));
      }
    }
  }
  if (fuzz::chance(rng, 0.35)) fuzz::mutate_bytes(rng, out);
  return out;
}

/// Every plain key in `node`, for mutations that add a key of the right family.
void keys_of(const YAML::Node& node, std::vector<std::string>& out) {
  if (node.IsMap())
    for (const auto& entry : node) {
      if (entry.first.IsScalar()) out.push_back(entry.first.Scalar());
      keys_of(entry.second, out);
    }
  else if (node.IsSequence())
    for (const auto& item : node) keys_of(item, out);
}

class FuzzConfig : public ::testing::TestWithParam<Loader> {};

TEST_P(FuzzConfig, MutatedFilesLoadOrThrowConfigErrorNamingTheFile) {
  const Loader& loader = GetParam();
  const fs::path source = fs::path(ILM_SOURCE_DIR) / "config";
  // A private copy of config/, so that relative bases resolve and the shipped files stay untouched.
  const fs::path dir =
      fs::temp_directory_path() / ("ilm_fuzz_config_" + std::to_string(getpid()) + "_" + loader.name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy(source, dir / "config", fs::copy_options::recursive);

  std::vector<fs::path> seeds;
  for (const auto& entry : fs::directory_iterator(source / loader.folder))
    if (entry.path().extension() == ".yaml") seeds.push_back(entry.path());
  std::sort(seeds.begin(), seeds.end());
  ASSERT_FALSE(seeds.empty());
  std::vector<std::string> texts, keys;
  for (const fs::path& seed : seeds) {
    texts.push_back(read_file(seed));
    keys_of(YAML::Load(texts.back()), keys);
  }

  fuzz::Budget budget("config." + loader.name, 1500, 3.0);
  std::map<std::string, unsigned long long> outcomes;
  double slowest = 0.0;
  while (budget.next()) {
    const std::size_t k = fuzz::pick(budget.rng(), seeds.size());
    const std::string text = mutate_yaml(budget.rng(), texts[k], keys);
    // Beside the original, so that `base: adult_size.yaml` and relative paths still resolve.
    const fs::path path = dir / "config" / loader.folder / ("fuzzed_" + seeds[k].filename().string());
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out << text;
    }
    const auto start = std::chrono::steady_clock::now();
    try {
      loader.load(path.string());
      ++outcomes["loaded"];
    } catch (const ConfigError& e) {
      ++outcomes[e.key().empty() ? "rejected (file)" : "rejected (key)"];
      const std::string what = e.what();
      // The message starts with the file it concerns: this one, or a base file of its chain.
      ASSERT_EQ(what.rfind(e.file(), 0), 0u) << what;
      ASSERT_EQ(e.file().rfind(dir.string(), 0), 0u) << "names no file of the run: " << what;
      ASSERT_FALSE(e.reason().empty()) << what;
    } catch (const std::exception& e) {
      const fs::path kept = fs::temp_directory_path() / ("ilm_fuzz_config_failure_" + loader.name + ".yaml");
      fs::copy_file(path, kept, fs::copy_options::overwrite_existing);
      FAIL() << "load_" << loader.name << " threw " << typeid(e).name()
             << " (not ilm::ConfigError): " << e.what() << "; iteration " << budget.done() << ", seed "
             << budget.seed() << ", input kept in " << kept;
    }
    slowest =
        std::max(slowest, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::ostringstream figures;
  for (const auto& [outcome, n] : outcomes) figures << outcome << " " << n << ", ";
  figures << "slowest load " << slowest << " s";
  budget.report(figures.str());
  // A load is a few milliseconds; seconds would be a hang in the making (quadratic work, a loop).
  EXPECT_LT(slowest, 2.0);
  // The mutations reached both outcomes: rejected files and ones that still load.
  EXPECT_GT(outcomes["loaded"], 0u);
  EXPECT_GT(outcomes["rejected (key)"] + outcomes["rejected (file)"], budget.done() / 4);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Loaders, FuzzConfig, ::testing::ValuesIn(loaders()),
                         [](const ::testing::TestParamInfo<Loader>& param_info) {
                           return param_info.param.name;
                         });

}  // namespace
}  // namespace ilm
