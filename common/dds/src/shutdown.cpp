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

ShutdownSignal::ShutdownSignal() {
  const sigset_t set = shutdown_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

bool ShutdownSignal::wait_for(std::chrono::milliseconds timeout) {
  if (requested_) return true;
  const sigset_t set = shutdown_signals();
  const auto ms = timeout.count() < 0 ? 0 : timeout.count();
  timespec ts{static_cast<time_t>(ms / 1000), static_cast<long>((ms % 1000) * 1000000)};
  requested_ = sigtimedwait(&set, nullptr, &ts) > 0;
  return requested_;
}

}  // namespace ilm::dds
