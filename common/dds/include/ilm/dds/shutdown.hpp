#pragma once
// SIGINT / SIGTERM handling for a service's main(): the signals are blocked in the constructing
// thread before Fast DDS starts its threads (they inherit the mask), and the main thread waits for
// them synchronously, so no DDS call ever runs inside a signal handler.

#include <chrono>

namespace ilm::dds {

class ShutdownSignal {
 public:
  /// Construct first thing in main(), before any DDS entity exists.
  ShutdownSignal();
  /// Waits up to `timeout`; true when SIGINT or SIGTERM arrived (and stays true afterwards).
  bool wait_for(std::chrono::milliseconds timeout);
  bool requested() const { return requested_; }

 private:
  bool requested_ = false;
};

}  // namespace ilm::dds
