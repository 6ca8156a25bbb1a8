#pragma once
// ilm-launch's output. On a pipe or a file (CI, `> log`): the lines as they come, each prefixed with
// its process's name. On a terminal the same lines, and below them the frame of the process that has
// the terminal (`terminal: true`, the monitor's live view): it gets a pseudo-terminal of its own, so
// it redraws as on a terminal, and the launcher keeps its newest frame at the bottom of the screen,
// redrawn in place, with the other processes' lines scrolling above it.
//
// The frames are what the process writes between the bytes of a synchronized update (DEC private
// mode 2026: ESC [ ? 2026 h ... ESC [ ? 2026 l), which ilm-monitor's LiveView brackets each redraw
// with; TerminalOutput splits the pseudo-terminal's bytes into such frames and plain lines.

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <mutex>
#include <string>
#include <vector>

namespace ilm::launch {

class Console {
 public:
  /// `out`: the launcher's standard output; `terminal`: whether it is a terminal (a frame is kept
  /// at the bottom only then); `size_fd`: the terminal whose size cuts the frame (-1: not cut).
  Console(std::ostream& out, bool terminal, int size_fd = -1);
  bool terminal() const { return terminal_; }
  /// One line of output, above the frame.
  void line(const std::string& text);
  /// The terminal process's newest frame, drawn in place of the one before.
  void frame(const std::vector<std::string>& lines);
  /// Leaves the frame where it is: the lines that follow go below it (the run is stopping, or the
  /// process ended).
  void release_frame();
  /// Releases the frame for good: later frames (the last redraws before a stopping process ends)
  /// are not drawn.
  void stop_frames();

 private:
  void erase_frame();
  void draw_frame();

  std::ostream& out_;
  bool terminal_;
  int size_fd_;
  std::mutex mutex_;
  std::vector<std::string> frame_;
  std::size_t drawn_ = 0;  // lines of the frame on the screen now
  bool stopped_ = false;
};

/// Splits the bytes of a pseudo-terminal into lines and frames (see above). Carriage returns and
/// the escape sequences inside a frame are dropped: a frame is handed on as plain lines.
class TerminalOutput {
 public:
  TerminalOutput(std::function<void(const std::string&)> on_line,
                 std::function<void(const std::vector<std::string>&)> on_frame);
  void feed(const char* data, std::size_t size);
  /// The end of the output: what is left is handed on as a line.
  void finish();

 private:
  std::function<void(const std::string&)> on_line_;
  std::function<void(const std::vector<std::string>&)> on_frame_;
  std::string pending_;
  bool in_frame_ = false;
};

/// `text` without its ANSI escape sequences (colours, cursor moves) and carriage returns: what a
/// log file keeps.
std::string without_escapes(const std::string& text);

}  // namespace ilm::launch
