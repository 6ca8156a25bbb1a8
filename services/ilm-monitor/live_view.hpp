#pragma once
// The once-a-second status: one line per process (state, alive, rates), the topics' rates and,
// with a team, one line per robot of the team (localized, quality, age, active solver). On
// a terminal it redraws in place with ANSI escapes; otherwise (under ilm-launch, in a pipe) it
// prints plain lines, since escapes would only garble a log.

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "monitor_app.hpp"

namespace ilm {

class LiveView {
 public:
  explicit LiveView(std::FILE* out);
  /// Prints the status for `counters` (MonitorApp::counters()) at system time `now` [s].
  void update(const MonitorSnapshot& counters, double now);
  /// The lines update() prints, without escapes (for tests and plain output).
  std::vector<std::string> lines(const MonitorSnapshot& counters, double now);

 private:
  std::FILE* out_;
  bool terminal_;
  std::size_t printed_ = 0;  // lines of the previous redraw, to move the cursor back over them
  double last_time_ = 0.0;
  std::map<std::string, unsigned long long> last_counts_;
  std::map<std::string, ProcessStatus> last_processes_;
};

}  // namespace ilm
