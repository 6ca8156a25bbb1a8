#pragma once
// When a Reader's callback runs (endpoints.hpp). Fast DDS's intra-process delivery, which
// components in one process get (component_host.hpp), runs a reader's listener on the writer's
// thread, inside write(). Run there, components would run one another's callbacks nested, each
// inside the other's locks: the ILM solver writes pose_estimate holding its lock, fusion's
// callback writes fused_state, and the solver's fused_state callback then waits for the lock its
// own thread holds (measured: the composed pipeline hung on its first fix). So a callback never
// runs inside another callback or inside a write:
//   - delivered inside a callback: queued on that thread and run when the outermost callback
//     returns, when no lock of any application is held (the order on the thread is kept);
//   - delivered inside a write from any other thread (a timer, a socket thread, which may hold
//     its application's locks): handed to one dispatch thread of the process;
//   - else (Fast DDS's receive threads, the usual case between processes): run at once.
// Between processes nothing changes: Fast DDS's receive threads call the listeners at top level.

#include <functional>

namespace ilm::dds {

/// Marks the thread as writing for its lifetime (Writer::write()).
class WriteScope {
 public:
  WriteScope();
  ~WriteScope();
  WriteScope(const WriteScope&) = delete;
  WriteScope& operator=(const WriteScope&) = delete;
};

/// True when a callback delivered now may run at once (neither in a callback nor in a write).
bool callback_may_run_now();

/// Marks the thread as running a callback for its lifetime; the outermost one runs the callbacks
/// queued meanwhile before it ends.
class CallbackScope {
 public:
  CallbackScope();
  ~CallbackScope();
  CallbackScope(const CallbackScope&) = delete;
  CallbackScope& operator=(const CallbackScope&) = delete;
};

/// Runs `callback` later, as above (callback_may_run_now() was false).
void defer_callback(std::function<void()> callback);

}  // namespace ilm::dds
