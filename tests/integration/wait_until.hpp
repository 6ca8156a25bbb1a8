#pragma once
// The one way integration and fuzz tests wait for something to happen (discovery, a sample, a
// process's start or exit, a health state): on the condition itself, with a deadline, so that a
// fast machine does not wait for nothing and a slow one is given the whole deadline.
// Fixed sleeps stay only where the subject of a test is a duration, each with its reason.

#include <chrono>
#include <thread>

namespace ilm::test {

/// Polls `condition` every 10 ms until it holds (true) or `timeout` passes (false, after one
/// last look).
template <class Condition>
bool wait_until(Condition condition, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return condition();
}

}  // namespace ilm::test
