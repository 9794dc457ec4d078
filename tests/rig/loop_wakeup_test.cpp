// The early wake-up of a periodic loop (common/rt/loop_wakeup.h, CyclicLoop::Start with an
// event body): a notification is handled before the next deadline, on the loop thread, and the
// periodic deadlines do not move.
#include "adcs/rt/loop_wakeup.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "adcs/rt/clock.h"
#include "adcs/rt/cyclic_loop.h"
#include "eventually.h"

namespace adcs::rt {
namespace {

using std::chrono::milliseconds;
using test_support::Eventually;

RtOptions PlainThread() {
  RtOptions o;
  o.fifo_priority = 0;
  o.lock_memory = false;
  return o;
}

// On a loaded machine threads start and run late, never early: poll, every 1 ms.
constexpr milliseconds kPoll{1};

TEST(LoopWakeupTest, WaitReturnsAtOnceWhenTheCountMovedAndAtTheDeadlineOtherwise) {
  LoopWakeup wakeup;
  const std::uint32_t seen = wakeup.count();
  wakeup.Notify();
  EXPECT_EQ(wakeup.count(), seen + 1);
  // GIVEN a notification already made, WHEN waiting against the old count, THEN it returns
  // (far before its 1 h deadline: the test would hang otherwise).
  wakeup.WaitUntil(seen, NowNs() + 3600 * kNsPerSecond);
  // AND a wait with nothing new returns no earlier than its deadline.
  const std::int64_t deadline = NowNs() + 20'000'000;
  while (NowNs() < deadline) wakeup.WaitUntil(wakeup.count(), deadline);
  EXPECT_GE(NowNs(), deadline);
}

TEST(CyclicLoopEventTest, ANotificationIsHandledBeforeTheNextDeadline) {
  // GIVEN a loop with a 1 h period (its first periodic body is an hour away)
  LoopWakeup wakeup;
  CyclicLoop loop(3600 * kNsPerSecond, PlainThread());
  std::atomic<int> periodic{0};
  std::atomic<int> events{0};
  std::atomic<bool> on_loop_thread{false};
  const std::thread::id caller = std::this_thread::get_id();
  loop.Start([&](std::int64_t) { return ++periodic > 100; },
             [&](std::int64_t) {
               on_loop_thread = std::this_thread::get_id() != caller;
               ++events;
             },
             wakeup);
  // WHEN another thread notifies, THEN the event body runs now, on the loop thread,
  wakeup.Notify();
  EXPECT_TRUE(Eventually([&] { return events.load() == 1; }, milliseconds(5000), kPoll));
  EXPECT_TRUE(on_loop_thread.load());
  // and a second notification is handled too.
  wakeup.Notify();
  EXPECT_TRUE(Eventually([&] { return events.load() == 2; }, milliseconds(5000), kPoll));
  EXPECT_EQ(periodic.load(), 0);
  // AND a stop does not wait for the deadline (Join would take an hour otherwise).
  loop.RequestStop();
  loop.Join();
  EXPECT_EQ(periodic.load(), 0);
}

TEST(CyclicLoopEventTest, NotificationsDoNotAddPeriodicCycles) {
  // GIVEN a 50 ms loop and a thread notifying it every 2 ms for 0.5 s
  constexpr std::int64_t kPeriod_ns = 50'000'000;
  LoopWakeup wakeup;
  CyclicLoop loop(kPeriod_ns, PlainThread());
  std::atomic<int> periodic{0};
  std::atomic<int> events{0};
  const std::int64_t start_ns = NowNs();
  loop.Start([&](std::int64_t) { ++periodic; return false; }, [&](std::int64_t) { ++events; },
             wakeup);
  while (NowNs() - start_ns < 10 * kPeriod_ns) {
    wakeup.Notify();
    std::this_thread::sleep_for(milliseconds(2));
  }
  loop.RequestStop();
  loop.Join();
  const std::int64_t elapsed_ns = NowNs() - start_ns;
  // THEN the events were handled, and there were never more periodic cycles than deadlines
  // passed (skip-never-burst holds with events in between).
  EXPECT_GT(events.load(), 0);
  EXPECT_GE(periodic.load(), 1);
  EXPECT_LE(periodic.load(), elapsed_ns / kPeriod_ns);
}

}  // namespace
}  // namespace adcs::rt
