#pragma once
// SIGINT / SIGTERM handling for a service's main(): the signals are blocked in the constructing
// thread before Fast DDS starts its threads (they inherit the mask), and the main thread waits for
// them synchronously, so no DDS call ever runs inside a signal handler. The components of one
// process (component_host.hpp) share a manual signal instead: the host's main thread waits for
// the real one and request()s the shared one, which every component's thread waits on.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>

namespace ilm::dds {

class ShutdownSignal {
 public:
  /// SIGINT and SIGTERM. Construct first thing in main(), before any DDS entity exists.
  ShutdownSignal();
  /// Set by request() only; no signal touched. Any number of threads may wait on it.
  struct Manual {};
  explicit ShutdownSignal(Manual);
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  /// Waits up to `timeout`; true when the shutdown was requested (and stays true afterwards).
  /// With signals, only one thread may wait.
  bool wait_for(std::chrono::milliseconds timeout);
  bool requested() const { return requested_; }
  /// Requests the shutdown as a signal would: every wait_for() returns true.
  void request();

 private:
  const bool from_signals_;
  std::atomic<bool> requested_{false};
  std::mutex mutex_;
  std::condition_variable requested_changed_;
};

}  // namespace ilm::dds
