#include "console.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <ostream>

namespace ilm::launch {
namespace {

constexpr const char* kFrameBegin = "\033[?2026h";
constexpr const char* kFrameEnd = "\033[?2026l";

}  // namespace

std::string without_escapes(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\r') continue;
    if (c != '\033') {
      out += c;
      continue;
    }
    // CSI: ESC [ parameters, then one final byte in @..~; any other escape: ESC and one byte.
    if (i + 1 < text.size() && text[i + 1] == '[') {
      i += 2;
      while (i < text.size() && !(text[i] >= '@' && text[i] <= '~')) ++i;
    } else {
      ++i;
    }
  }
  return out;
}

Console::Console(std::ostream& out, bool terminal, int size_fd)
    : out_(out), terminal_(terminal), size_fd_(size_fd) {}

void Console::erase_frame() {
  // Back to the frame's first line and clear from there to the end of the screen.
  if (drawn_ > 0) out_ << "\r\033[" << drawn_ << "A\033[J";
  drawn_ = 0;
}

void Console::draw_frame() {
  // Cut to the screen: a wrapped line or a frame taller than the screen could not be erased again.
  std::size_t columns = 0, rows = 0;
  if (winsize size{}; size_fd_ >= 0 && ioctl(size_fd_, TIOCGWINSZ, &size) == 0) {
    columns = size.ws_col;
    rows = size.ws_row;
  }
  for (const std::string& line : frame_) {
    if (rows > 2 && drawn_ + 2 >= rows) break;
    out_ << (columns > 1 && line.size() >= columns ? line.substr(0, columns - 1) : line) << '\n';
    ++drawn_;
  }
}

void Console::line(const std::string& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (terminal_) erase_frame();
  out_ << text << '\n';
  if (terminal_) draw_frame();
  out_ << std::flush;
}

void Console::frame(const std::vector<std::string>& lines) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!terminal_) {
    for (const std::string& l : lines) out_ << l << '\n';
    out_ << std::flush;
    return;
  }
  if (stopped_) return;
  erase_frame();
  frame_ = lines;
  draw_frame();
  out_ << std::flush;
}

void Console::release_frame() {
  std::lock_guard<std::mutex> lock(mutex_);
  frame_.clear();
  drawn_ = 0;
}

void Console::stop_frames() {
  release_frame();
  std::lock_guard<std::mutex> lock(mutex_);
  stopped_ = true;
}

TerminalOutput::TerminalOutput(std::function<void(const std::string&)> on_line,
                               std::function<void(const std::vector<std::string>&)> on_frame)
    : on_line_(std::move(on_line)), on_frame_(std::move(on_frame)) {}

void TerminalOutput::feed(const char* data, std::size_t size) {
  pending_.append(data, size);
  for (;;) {
    if (in_frame_) {
      const std::size_t end = pending_.find(kFrameEnd);
      if (end == std::string::npos) return;
      // The frame's own cursor moves (back over its previous redraw) go: the console places it.
      std::vector<std::string> lines;
      std::string text = without_escapes(pending_.substr(0, end));
      for (std::size_t from = 0, eol; from < text.size(); from = eol + 1) {
        eol = text.find('\n', from);
        if (eol == std::string::npos) eol = text.size();
        lines.push_back(text.substr(from, eol - from));
      }
      pending_.erase(0, end + std::char_traits<char>::length(kFrameEnd));
      in_frame_ = false;
      on_frame_(lines);
      continue;
    }
    const std::size_t begin = pending_.find(kFrameBegin), eol = pending_.find('\n');
    if (eol != std::string::npos && (begin == std::string::npos || eol < begin)) {
      std::string line = pending_.substr(0, eol);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      pending_.erase(0, eol + 1);
      on_line_(line);
      continue;
    }
    if (begin == std::string::npos) return;
    if (begin > 0) on_line_(pending_.substr(0, begin));  // a line the frame interrupted
    pending_.erase(0, begin + std::char_traits<char>::length(kFrameBegin));
    in_frame_ = true;
  }
}

void TerminalOutput::finish() {
  if (!pending_.empty() && !in_frame_) on_line_(pending_);
  pending_.clear();
  in_frame_ = false;
}

}  // namespace ilm::launch
