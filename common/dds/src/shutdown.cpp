#include "ilm/dds/shutdown.hpp"

#include <csignal>
#include <ctime>

namespace ilm::dds {
namespace {

sigset_t shutdown_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

ShutdownSignal::ShutdownSignal() : from_signals_(true) {
  const sigset_t set = shutdown_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

ShutdownSignal::ShutdownSignal(Manual) : from_signals_(false) {}

bool ShutdownSignal::wait_for(std::chrono::milliseconds timeout) {
  if (requested_) return true;
  const auto ms = timeout.count() < 0 ? 0 : timeout.count();
  if (!from_signals_) {
    std::unique_lock<std::mutex> lock(mutex_);
    return requested_changed_.wait_for(lock, std::chrono::milliseconds(ms),
                                       [this] { return requested_.load(); });
  }
  const sigset_t set = shutdown_signals();
  timespec ts{static_cast<time_t>(ms / 1000), static_cast<long>((ms % 1000) * 1000000)};
  if (sigtimedwait(&set, nullptr, &ts) > 0) requested_ = true;
  return requested_;
}

void ShutdownSignal::request() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    requested_ = true;
  }
  requested_changed_.notify_all();
}

}  // namespace ilm::dds
