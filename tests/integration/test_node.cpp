// ilm-node's command line (ilm/dds/component_host.hpp, docs/composition.md) as a user meets it: a
// node without components, an unknown or repeated one, and a component's bad file are refused with
// exit status 1 and a message that names what is wrong, before any component runs; --help lists
// every component. (The composed pipeline itself: test_pipeline, test_failover, test_clean_shutdown.)
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

#include "child_process.hpp"
#include "test_domains.hpp"

namespace ilm {
namespace {

using ::testing::HasSubstr;

struct Outcome {
  int status = -1;     ///< the exit status, -1 when it did not exit normally
  std::string output;  ///< stdout and stderr
};

/// Runs ilm-node with `args` (shell words) on this test's domain and waits for it.
Outcome run_node(const std::string& args) {
  const std::string command = test::service_binary("ilm-node") + " --domain " +
                              std::to_string(test::domain(0)) + " " + args + " 2>&1";
  Outcome out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buffer{};
  while (const std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe))
    out.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  out.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

TEST(Node, WithoutAComponentItSaysWhichItHasAndExits1) {
  const Outcome out = run_node("--duration 1");
  EXPECT_EQ(out.status, 1) << out.output;
  EXPECT_THAT(out.output, HasSubstr("no component chosen"));
  EXPECT_THAT(out.output, HasSubstr("perception, solver, amcl, fusion, gamecontroller"));
}

TEST(Node, AnUnknownOrRepeatedComponentIsRefused) {
  const Outcome unknown = run_node("--duration 1 --components perception,localizer");
  EXPECT_EQ(unknown.status, 1) << unknown.output;
  EXPECT_THAT(unknown.output, HasSubstr("no component 'localizer'"));
  const Outcome twice = run_node("--duration 1 --components solver,solver");
  EXPECT_EQ(twice.status, 1) << twice.output;
  EXPECT_THAT(twice.output, HasSubstr("'solver' is listed twice"));
  // A component's option given to another one is CLI11's error (status 109: an extra argument).
  const Outcome misplaced = run_node("--duration 1 perception --field config/field/adult_size.yaml");
  EXPECT_NE(misplaced.status, 0) << misplaced.output;
  EXPECT_THAT(misplaced.output, HasSubstr("--field"));
}

TEST(Node, AComponentsBadFileNamesTheComponentAndTheFileAndNothingRuns) {
  const Outcome out = run_node("--duration 5 solver fusion --config /nonexistent/ilm.yaml");
  EXPECT_EQ(out.status, 1) << out.output;
  EXPECT_THAT(out.output, HasSubstr("component fusion"));
  EXPECT_THAT(out.output, HasSubstr("/nonexistent/ilm.yaml"));
  EXPECT_THAT(out.output, ::testing::Not(HasSubstr("running"))) << "a component ran";
}

TEST(Node, HelpListsEveryComponentAndAComponentsHelpItsOwnOptions) {
  const Outcome help = run_node("--help");
  EXPECT_EQ(help.status, 0);
  for (const char* name : {"perception", "solver", "amcl", "fusion", "gamecontroller"})
    EXPECT_THAT(help.output, HasSubstr(name));
  const Outcome fusion = run_node("fusion --help");
  EXPECT_EQ(fusion.status, 0);
  EXPECT_THAT(fusion.output, HasSubstr("--state-file"));
  EXPECT_THAT(fusion.output, HasSubstr("--process-name"));
}

}  // namespace
}  // namespace ilm
