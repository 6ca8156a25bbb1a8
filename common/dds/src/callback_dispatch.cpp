#include "ilm/dds/callback_dispatch.hpp"

#include <spdlog/spdlog.h>

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

namespace ilm::dds {
namespace {

thread_local int t_writes = 0;                           // WriteScope depth
thread_local int t_callbacks = 0;                        // CallbackScope depth
thread_local std::deque<std::function<void()>> t_queue;  // delivered inside a callback

void run_guarded(const std::function<void()>& callback) {
  try {
    callback();
  } catch (const std::exception& e) {
    spdlog::error("a DDS sample's callback failed: {}", e.what());
  }
}

/// The process's one thread for callbacks delivered inside a write outside any callback.
class DispatchThread {
 public:
  DispatchThread() : thread_([this] { run(); }) {}
  ~DispatchThread() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }
  void post(std::function<void()> callback) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(std::move(callback));
    }
    wake_.notify_one();
  }

 private:
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, and nothing left
      std::function<void()> callback = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      {
        CallbackScope scope;
        run_guarded(callback);
      }
      lock.lock();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> queue_;
  bool stop_ = false;
  std::thread thread_;  // last: starts once the members above exist
};

DispatchThread& dispatch_thread() {
  static DispatchThread thread;
  return thread;
}

}  // namespace

WriteScope::WriteScope() {
  ++t_writes;
}

WriteScope::~WriteScope() {
  --t_writes;
}

bool callback_may_run_now() {
  return t_callbacks == 0 && t_writes == 0;
}

CallbackScope::CallbackScope() {
  ++t_callbacks;
}

CallbackScope::~CallbackScope() {
  if (t_callbacks > 1) {
    --t_callbacks;
    return;
  }
  // The outermost callback: run what was delivered meanwhile, still marked as in a callback, so
  // that what those deliver is queued behind them.
  while (!t_queue.empty()) {
    std::function<void()> callback = std::move(t_queue.front());
    t_queue.pop_front();
    run_guarded(callback);
  }
  --t_callbacks;
}

void defer_callback(std::function<void()> callback) {
  if (t_callbacks > 0) {
    t_queue.push_back(std::move(callback));
    return;
  }
  dispatch_thread().post(std::move(callback));
}

}  // namespace ilm::dds
