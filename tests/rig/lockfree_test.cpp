// The lock-free hand-overs between listener/RT/non-RT threads, and the timing statistics.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <thread>

#include "adcs/dds/latest_slot.h"
#include "adcs/rt/spsc_ring.h"
#include "adcs/rt/timing_stats.h"

namespace adcs {
namespace {

// Every field of a stored value equals its first: a torn read would mix two stores.
struct Probe {
  std::array<std::uint64_t, 12> v{};
};

TEST(LatestSlotTest, EmptyUntilTheFirstStoreThenNewest) {
  dds::LatestSlot<Probe> slot;
  EXPECT_FALSE(slot.Load().has_value());
  Probe p;
  p.v.fill(7);
  slot.Store(p);
  p.v.fill(8);
  slot.Store(p);
  ASSERT_TRUE(slot.Load().has_value());
  EXPECT_EQ(slot.Load()->v[11], 8U);
  EXPECT_EQ(slot.stores(), 2U);
}

TEST(LatestSlotTest, ReaderNeverSeesATornValueUnderConcurrentStores) {
  // The test proves that reads overlapped writes, from the outside (the slot does not count its
  // retries): the writer publishes the index of each Store before it begins (`begun`) and after
  // it completes (`ended`); the reader reads `ended` before each Load and `begun` after it.
  // begun_after > ended_before means a Store was in progress during that Load. Such overlaps
  // need the two threads on two CPUs at once (or the writer preempted mid-Store), which a
  // loaded machine gives less often, so the run goes on until kWantedOverlaps were seen, bounded
  // by kMaxStores (a few seconds at most).
  constexpr std::uint64_t kMinStores = 200'000;
  constexpr std::uint64_t kMaxStores = 20'000'000;
  constexpr long kWantedOverlaps = 1000;
  // GIVEN a writer thread storing 1, 2, 3, ... as fast as it can
  dds::LatestSlot<Probe> slot;
  std::atomic<std::uint64_t> begun{0};
  std::atomic<std::uint64_t> ended{0};
  std::atomic<bool> enough{false};
  std::atomic<bool> done{false};
  std::thread writer([&] {
    Probe p;
    for (std::uint64_t i = 1; i <= kMaxStores && !(i > kMinStores && enough.load()); ++i) {
      p.v.fill(i);
      begun.store(i);
      slot.Store(p);
      ended.store(i);
    }
    done = true;
  });
  // WHEN the reader loads concurrently
  std::uint64_t last = 0;
  long torn = 0;
  long out_of_window = 0;
  long overlaps = 0;
  while (!done.load()) {
    const std::uint64_t ended_before = ended.load();
    const auto p = slot.Load();
    const std::uint64_t begun_after = begun.load();
    if (!p) continue;
    // THEN each value is whole, never goes backwards, and is one that was the newest complete
    // value during the Load: at least the last Store ended before it, at most the last begun.
    for (const auto x : p->v) torn += x != p->v[0] ? 1 : 0;
    EXPECT_GE(p->v[0], last);
    last = p->v[0];
    out_of_window += p->v[0] < ended_before || p->v[0] > begun_after ? 1 : 0;
    if (begun_after > ended_before && ++overlaps >= kWantedOverlaps) enough = true;
  }
  writer.join();
  EXPECT_EQ(torn, 0);
  EXPECT_EQ(out_of_window, 0);
  // AND reads did overlap writes, so the checks above saw the seqlock under contention.
  EXPECT_GT(overlaps, 0) << "no Load overlapped a Store in " << ended.load() << " stores";
  EXPECT_EQ(slot.Load()->v[0], ended.load());
}

TEST(SpscRingTest, FifoOrderAndFullRingDropsAndCounts) {
  rt::SpscRing<int, 4> ring;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.TryPush(i));
  EXPECT_FALSE(ring.TryPush(99));  // full: the producer never waits
  EXPECT_EQ(ring.dropped(), 1U);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(ring.TryPop(), i);
  EXPECT_FALSE(ring.TryPop().has_value());
}

TEST(SpscRingTest, TransfersEveryItemBetweenTwoThreads) {
  rt::SpscRing<long, 1024> ring;
  constexpr long kItems = 300000;
  std::thread producer([&] {
    for (long i = 0; i < kItems;) {
      if (ring.TryPush(i)) ++i;
    }
  });
  long expected = 0;
  while (expected < kItems) {
    if (const auto x = ring.TryPop()) {
      ASSERT_EQ(*x, expected);
      ++expected;
    }
  }
  producer.join();
}

TEST(TimingStatsTest, NearestRankPercentiles) {
  std::vector<std::int64_t> v;
  for (int i = 1000; i >= 1; --i) v.push_back(i);  // 1..1000, reversed
  EXPECT_EQ(rt::Percentile(v, 0.5), 500);
  EXPECT_EQ(rt::Percentile(v, 0.99), 990);
  EXPECT_EQ(rt::Percentile(v, 0.999), 999);
  EXPECT_EQ(rt::Percentile(v, 1.0), 1000);
  std::vector<std::int64_t> none;
  EXPECT_EQ(rt::Percentile(none, 0.5), 0);
}

TEST(TimingStatsTest, WindowsResetButTheRunAccumulates) {
  rt::TimingStats stats;
  stats.Add({10, 100, 0});
  stats.Add({30, 300, 2});
  const auto w1 = stats.TakeWindow();
  EXPECT_EQ(w1.cycles, 2U);
  EXPECT_EQ(w1.overruns, 2U);
  EXPECT_EQ(w1.wake_latency.max_ns, 30);
  EXPECT_EQ(w1.wake_latency.last_ns, 30);
  stats.Add({20, 200, 1});
  const auto w2 = stats.TakeWindow();
  EXPECT_EQ(w2.cycles, 1U);
  EXPECT_EQ(w2.exec.max_ns, 200);
  const auto run = stats.Run();
  EXPECT_EQ(run.cycles, 3U);
  EXPECT_EQ(run.overruns, 3U);
  EXPECT_EQ(run.wake_latency.p50_ns, 20);
}

}  // namespace
}  // namespace adcs
