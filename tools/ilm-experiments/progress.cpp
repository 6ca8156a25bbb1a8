#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace ilm::experiments {

Progress::Progress(std::string label, long total)
    : label_(std::move(label)), total_(std::max(total, 1L)), terminal_(isatty(STDERR_FILENO) == 1) {
  draw(0);
}

Progress::~Progress() {
  finish();
}

void Progress::advance(long steps) {
  done_ = std::min(done_ + steps, total_);
  draw(static_cast<int>(100 * done_ / total_));
}

void Progress::finish() {
  if (finished_) return;
  done_ = total_;
  draw(100);
  finished_ = true;
}

void Progress::draw(int percent) {
  if (percent == shown_percent_) return;
  if (!terminal_) {
    // Plain lines: only at 0, 10, ..., 100 %.
    if (percent / 10 == shown_percent_ / 10 && shown_percent_ >= 0) return;
    shown_percent_ = percent;
    std::fprintf(stderr, "  %s: %d %%\n", label_.c_str(), percent / 10 * 10);
    return;
  }
  shown_percent_ = percent;
  constexpr int kWidth = 30;
  const int filled = percent * kWidth / 100;
  std::fprintf(stderr, "\r  %-28s [%s%s] %3d %%", label_.c_str(),
               std::string(static_cast<std::size_t>(filled), '#').c_str(),
               std::string(static_cast<std::size_t>(kWidth - filled), ' ').c_str(), percent);
  if (percent >= 100) std::fputc('\n', stderr);
  std::fflush(stderr);
}

}  // namespace ilm::experiments
