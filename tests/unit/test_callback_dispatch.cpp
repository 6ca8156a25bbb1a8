// When a reader's callback runs (ilm/dds/callback_dispatch.hpp): never inside another callback
// or a write, so that components in one process, whose samples Fast DDS delivers inside write(),
// never run one another's callbacks inside their own locks. Driven here without DDS: the scopes
// and deferrals a dds::Reader and a dds::Writer make.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "ilm/dds/callback_dispatch.hpp"
#include "ilm/dds/endpoints.hpp"

namespace ilm::dds {
namespace {

using ::testing::ElementsAre;

/// What a Reader does with a sample: run the callback now, or later.
void deliver(const std::function<void()>& callback) {
  if (callback_may_run_now()) {
    const CallbackScope scope;
    callback();
  } else {
    defer_callback(callback);
  }
}

TEST(CallbackDispatch, AtTopLevelACallbackRunsAtOnce) {
  std::vector<std::string> order;
  deliver([&] { order.push_back("a"); });
  EXPECT_THAT(order, ElementsAre("a"));
}

TEST(CallbackDispatch, ACallbackDeliveredInsideACallbackRunsAfterItInOrder) {
  std::vector<std::string> order;
  std::mutex lock_of_a;  // what a component holds while it writes
  deliver([&] {
    std::lock_guard<std::mutex> held(lock_of_a);
    order.push_back("a begins");
    // a writes twice; the readers' callbacks take a's lock too: nested, they would deadlock.
    deliver([&] {
      std::lock_guard<std::mutex> again(lock_of_a);
      order.push_back("b");
      deliver([&] { order.push_back("d, delivered by b"); });
    });
    deliver([&] {
      std::lock_guard<std::mutex> again(lock_of_a);
      order.push_back("c");
    });
    order.push_back("a ends");
  });
  EXPECT_THAT(order, ElementsAre("a begins", "a ends", "b", "c", "d, delivered by b"));
  // Done: the next one runs at once again.
  deliver([&] { order.push_back("e"); });
  EXPECT_EQ(order.back(), "e");
}

TEST(CallbackDispatch, ACallbackDeliveredInsideAWriteOfAnotherThreadRunsOnTheDispatchThread) {
  std::mutex lock_of_timer;  // a timer thread holds its lock while it writes
  std::mutex mutex;
  std::condition_variable ran;
  std::thread::id ran_on;
  bool done = false;
  const std::thread::id writer = std::this_thread::get_id();
  {
    std::lock_guard<std::mutex> held(lock_of_timer);
    const WriteScope writing;
    EXPECT_FALSE(callback_may_run_now());
    deliver([&] {
      std::lock_guard<std::mutex> takes(lock_of_timer);  // would deadlock if run inside the write
      std::lock_guard<std::mutex> l(mutex);
      ran_on = std::this_thread::get_id();
      done = true;
      ran.notify_one();
    });
  }
  std::unique_lock<std::mutex> l(mutex);
  ASSERT_TRUE(ran.wait_for(l, std::chrono::seconds(5), [&] { return done; }));
  EXPECT_NE(ran_on, writer);
  EXPECT_TRUE(callback_may_run_now());
}

// A deferred callback can run after its Reader is gone: the Reader ends its callback first, and a
// call after that does nothing.
TEST(CallbackDispatch, AReadersCallbackCalledAfterItsEndDoesNothing) {
  int seen = 0;
  auto callback =
      std::make_shared<ReaderCallback<int>>([&](const int& v, const fdds::SampleInfo&) { seen += v; });
  const fdds::SampleInfo info{};
  (*callback)(1, info);
  callback->end();
  (*callback)(10, info);
  EXPECT_EQ(seen, 1);
}

}  // namespace
}  // namespace ilm::dds
