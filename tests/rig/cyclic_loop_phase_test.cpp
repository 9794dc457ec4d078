// Where a periodic loop's deadlines sit (common/rt/cyclic_loop.h, LoopPhase) and what the loop
// thread's RT set-up obtains for its sleeps (timer slack).
#include <gtest/gtest.h>
#include <sys/utsname.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <stdexcept>

#include "adcs/rt/clock.h"
#include "adcs/rt/cyclic_loop.h"

namespace adcs::rt {
namespace {

constexpr std::int64_t kMs = 1'000'000;

bool KernelAtLeast(int major, int minor) {
  utsname u{};
  int got_major = 0;
  int got_minor = 0;
  if (uname(&u) != 0 || std::sscanf(u.release, "%d.%d", &got_major, &got_minor) != 2) return false;
  return got_major > major || (got_major == major && got_minor >= minor);
}

RtOptions PlainThread() {
  RtOptions o;
  o.fifo_priority = 0;
  o.lock_memory = false;
  return o;
}

TEST(FirstDeadlineTest, UnalignedIsOnePeriodFromNow) {
  EXPECT_EQ(FirstDeadlineNs(123'456'789, 10 * kMs, {}), 133'456'789);
}

TEST(FirstDeadlineTest, AlignedIsTheNextGridPointPlusOffsetAtLeastOnePeriodAway) {
  const LoopPhase phase{10 * kMs, kMs / 2};
  // now + period = 1003.2 ms: the next instant ≡ 0.5 ms (mod 10 ms) is 1010.5 ms.
  EXPECT_EQ(FirstDeadlineNs(993'200'000, 10 * kMs, phase), 1'010'500'000);
  // Exactly on a grid point: that point.
  EXPECT_EQ(FirstDeadlineNs(1'000'500'000, 10 * kMs, phase), 1'010'500'000);
  // One nanosecond past it: the next one.
  EXPECT_EQ(FirstDeadlineNs(1'000'500'001, 10 * kMs, phase), 1'020'500'000);
  // A 1 ms loop on a 10 ms grid (the plant: steps every 1 ms, sensors at multiples of 10 ms).
  EXPECT_EQ(FirstDeadlineNs(5'000'000'100, kMs, {10 * kMs, 0}), 5'010'000'000);
}

TEST(CyclicLoopPhaseTest, RejectsAGridThatIsNotAMultipleOfThePeriodOrAnOffsetOffTheGrid) {
  EXPECT_THROW(CyclicLoop(3 * kMs, PlainThread(), {10 * kMs, 0}), std::invalid_argument);
  EXPECT_THROW(CyclicLoop(kMs, PlainThread(), {10 * kMs, 10 * kMs}), std::invalid_argument);
  EXPECT_THROW(CyclicLoop(kMs, PlainThread(), {10 * kMs, -1}), std::invalid_argument);
  EXPECT_THROW(CyclicLoop(kMs, PlainThread(), {-kMs, 0}), std::invalid_argument);
  EXPECT_NO_THROW(CyclicLoop(kMs, PlainThread(), {10 * kMs, 9 * kMs}));
}

TEST(CyclicLoopPhaseTest, EveryDeadlineKeepsThePhase) {
  // GIVEN a 2 ms loop whose deadlines sit 0.7 ms after each multiple of 4 ms
  const LoopPhase phase{4 * kMs, 7 * kMs / 10};
  CyclicLoop loop(2 * kMs, PlainThread(), phase);
  std::array<std::int64_t, 20> intended{};
  std::atomic<std::size_t> cycles{0};
  // WHEN it runs 20 cycles
  loop.Start([&](std::int64_t intended_ns) {
    const std::size_t i = cycles.fetch_add(1);
    intended[i] = intended_ns;
    return i + 1 == intended.size();
  });
  loop.Join();
  // THEN the first deadline is on the phase and the others follow one period apart, whatever
  // the wake-ups were (a late cycle skips whole periods, so it keeps the phase too).
  ASSERT_EQ(cycles.load(), intended.size());
  EXPECT_EQ(intended[0] % phase.grid_ns, phase.offset_ns);
  for (std::size_t i = 1; i < intended.size(); ++i) {
    EXPECT_EQ((intended[i] - intended[0]) % (2 * kMs), 0) << "cycle " << i;
    EXPECT_GT(intended[i], intended[i - 1]) << "cycle " << i;
  }
}

TEST(CyclicLoopPhaseTest, TheLoopThreadGetsTheTimerSlackAskedFor) {
  // Linux gives a SCHED_OTHER thread 50 µs of slack by default; the loop thread gets what
  // its options ask for (1 ns by default).
  RtOptions options = PlainThread();
  options.timer_slack_ns = 1;
  CyclicLoop loop(kMs, options);
  const RtReport got = loop.Start([](std::int64_t) { return true; });
  loop.Join();
  EXPECT_EQ(got.timer_slack_ns, 1);
  options.timer_slack_ns = 20'000;
  CyclicLoop other(kMs, options);
  EXPECT_EQ(other.Start([](std::int64_t) { return true; }).timer_slack_ns, 20'000);
  other.Join();
}

TEST(CyclicLoopPhaseTest, ASchedOtherLoopThreadGetsTheFairSliceAskedFor) {
  RtOptions options = PlainThread();  // SCHED_OTHER
  options.fair_slice_ns = 300'000;
  CyclicLoop loop(kMs, options);
  const RtReport got = loop.Start([](std::int64_t) { return true; });
  loop.Join();
  // Linux ≥ 6.12 (EEVDF) reports the slice in force; older kernels (CFS) report none.
  EXPECT_EQ(got.fair_slice_ns, KernelAtLeast(6, 12) ? 300'000 : 0);
}

}  // namespace
}  // namespace adcs::rt
