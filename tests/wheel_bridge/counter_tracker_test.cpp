#include "adcs/wheel/protocol/counter_tracker.h"

#include <gtest/gtest.h>

namespace adcs::wheel {
namespace {

TEST(CounterTrackerTest, AcceptsSequenceAcrossWrap) {
  // GIVEN a tracker WHEN counters 250..255,0..5 arrive THEN all are accepted, none lost
  CounterTracker t;
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(t.Check(static_cast<std::uint8_t>(250 + i)), FrameStatus::kOk) << i;
  }
  EXPECT_EQ(t.lost(), 0U);
}

TEST(CounterTrackerTest, CountsGapAsLost) {
  // GIVEN counter 10 accepted WHEN 14 arrives THEN it is accepted and 3 frames are lost
  CounterTracker t;
  ASSERT_EQ(t.Check(10), FrameStatus::kOk);
  EXPECT_EQ(t.Check(14), FrameStatus::kOk);
  EXPECT_EQ(t.lost(), 3U);
}

TEST(CounterTrackerTest, RejectsRepeatedForever) {
  // GIVEN counter 7 accepted WHEN 7 arrives again ten times THEN every one is rejected as
  // repeated (a frozen sender is never re-synchronised)
  CounterTracker t;
  ASSERT_EQ(t.Check(7), FrameStatus::kOk);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(t.Check(7), FrameStatus::kRepeatedCounter);
  EXPECT_EQ(t.Check(8), FrameStatus::kOk);
}

TEST(CounterTrackerTest, RejectsOlderFrame) {
  // GIVEN counter 100 accepted WHEN 99 arrives (delayed duplicate) THEN it is stale
  CounterTracker t;
  ASSERT_EQ(t.Check(100), FrameStatus::kOk);
  EXPECT_EQ(t.Check(99), FrameStatus::kStaleCounter);
  EXPECT_EQ(t.Check(101), FrameStatus::kOk);
  EXPECT_EQ(t.lost(), 0U);
}

TEST(CounterTrackerTest, ResynchronisesAfterSenderRestart) {
  // GIVEN a stream at counter 60 WHEN the sender restarts at 0 and counts on
  CounterTracker t;
  ASSERT_EQ(t.Check(60), FrameStatus::kOk);
  // THEN kResyncAfter frames are rejected as stale, the next one is accepted
  for (int i = 0; i < CounterTracker::kResyncAfter; ++i) {
    EXPECT_EQ(t.Check(static_cast<std::uint8_t>(200 + i)), FrameStatus::kStaleCounter) << i;
  }
  EXPECT_EQ(t.Check(static_cast<std::uint8_t>(200 + CounterTracker::kResyncAfter)), FrameStatus::kOk);
  EXPECT_EQ(t.resyncs(), 1U);
  EXPECT_EQ(t.Check(static_cast<std::uint8_t>(201 + CounterTracker::kResyncAfter)), FrameStatus::kOk);
}

TEST(CounterTrackerTest, ResetAcceptsAnyCounter) {
  // GIVEN counter 5 accepted WHEN reset THEN the same counter is accepted again
  CounterTracker t;
  ASSERT_EQ(t.Check(5), FrameStatus::kOk);
  t.Reset();
  EXPECT_EQ(t.Check(5), FrameStatus::kOk);
}

}  // namespace
}  // namespace adcs::wheel
