// ilm-launch's screen on a terminal: the monitor's newest frame stays at the bottom, erased and
// drawn again below every line another process prints; without a terminal, lines only. And the
// pseudo-terminal's bytes split into frames and lines as the monitor's LiveView writes them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "console.hpp"

namespace ilm::launch {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;

TEST(LaunchConsole, OnATerminalTheFrameStaysBelowTheLinesThatFollowIt) {
  std::ostringstream out;
  Console console(out, /*terminal=*/true);
  console.line("[ilm-launch] starting");
  console.frame({"ilm-monitor 06:41:13", "robot1: localized for 12 s"});
  console.line("[ilm-solver] a line");
  // Back up over the two lines of the frame, clear, the line, the frame again.
  EXPECT_EQ(out.str(),
            "[ilm-launch] starting\n"
            "ilm-monitor 06:41:13\nrobot1: localized for 12 s\n"
            "\r\033[2A\033[J[ilm-solver] a line\n"
            "ilm-monitor 06:41:13\nrobot1: localized for 12 s\n");
  out.str("");
  console.frame({"ilm-monitor 06:41:14", "robot1: LOST for 0.5 s", "processes: ..."});
  EXPECT_EQ(out.str(), "\r\033[2A\033[Jilm-monitor 06:41:14\nrobot1: LOST for 0.5 s\nprocesses: ...\n");
  // Released (the run stops): the frame stays, the next lines go below it untouched.
  console.release_frame();
  out.str("");
  console.line("[ilm-launch] stopping");
  EXPECT_EQ(out.str(), "[ilm-launch] stopping\n");
  // A restarted monitor draws again; once the run stops, its last redraws are not drawn.
  out.str("");
  console.frame({"ilm-monitor 06:41:20"});
  EXPECT_EQ(out.str(), "ilm-monitor 06:41:20\n");
  console.stop_frames();
  out.str("");
  console.frame({"ilm-monitor 06:41:21"});
  console.line("[ilm-monitor] summary");
  EXPECT_EQ(out.str(), "[ilm-monitor] summary\n");
}

TEST(LaunchConsole, WithoutATerminalThereAreOnlyLines) {
  std::ostringstream out;
  Console console(out, /*terminal=*/false);
  console.line("[a] one");
  console.line("[b] two");
  EXPECT_EQ(out.str(), "[a] one\n[b] two\n");
  EXPECT_EQ(out.str().find('\033'), std::string::npos);
}

struct Collected {
  std::vector<std::string> lines;
  std::vector<std::vector<std::string>> frames;
  TerminalOutput output{[this](const std::string& l) { lines.push_back(l); },
                        [this](const std::vector<std::string>& f) { frames.push_back(f); }};
};

TEST(LaunchConsole, ThePseudoTerminalsBytesSplitIntoLinesAndFrames) {
  Collected c;
  // As LiveView writes on a terminal (the pty turns \n into \r\n): a log line, a first frame, a
  // second one that moves back over the first, then the summary.
  const std::string bytes =
      "\033[32mmonitoring robot1\033[0m\r\n"
      "\033[?2026hilm-monitor 06:41:13\r\nrobot1: no fused_state yet\r\n\033[?2026l"
      "\033[?2026h\r\033[2A\033[Jilm-monitor 06:41:14\r\nrobot1: localized for 0.2 s\r\n\033[?2026l"
      "ilm-monitor: 10 fused states\r\n";
  // Fed a few bytes at a time: a read may end anywhere, inside a bracket too.
  for (std::size_t i = 0; i < bytes.size(); i += 5)
    c.output.feed(bytes.data() + i, std::min<std::size_t>(5, bytes.size() - i));
  c.output.finish();
  EXPECT_THAT(c.lines, ElementsAre("\033[32mmonitoring robot1\033[0m", "ilm-monitor: 10 fused states"));
  ASSERT_EQ(c.frames.size(), 2u);
  EXPECT_THAT(c.frames[0], ElementsAre("ilm-monitor 06:41:13", "robot1: no fused_state yet"));
  EXPECT_THAT(c.frames[1], ElementsAre("ilm-monitor 06:41:14", "robot1: localized for 0.2 s"));
}

TEST(LaunchConsole, AnUnfinishedLineIsHandedOnAtTheEnd) {
  Collected c;
  c.output.feed("last words", 10);
  EXPECT_THAT(c.lines, IsEmpty());
  c.output.finish();
  EXPECT_THAT(c.lines, ElementsAre("last words"));
}

TEST(LaunchConsole, ALogFileGetsTheTextWithoutEscapes) {
  EXPECT_EQ(without_escapes("\033[1m\033[31merror\033[0m: \r\033[2A\033[Jgone\r"), "error: gone");
}

}  // namespace
}  // namespace ilm::launch
