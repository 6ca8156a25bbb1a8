#pragma once
// Progress of a long experiment on stderr: a bar redrawn in place when stderr is a terminal,
// plain lines every 10 % otherwise (logs and ctest output stay readable).

#include <string>

namespace ilm::experiments {

class Progress {
 public:
  Progress(std::string label, long total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(long steps = 1);
  void finish();

 private:
  void draw(int percent);

  std::string label_;
  long total_, done_ = 0;
  int shown_percent_ = -1;
  bool terminal_, finished_ = false;
};

}  // namespace ilm::experiments
