#include "adcs/monitor/sequence_tracker.h"

#include <gtest/gtest.h>

namespace adcs::monitor {
namespace {

constexpr double kFractionTol = 1e-12;

TEST(SequenceTrackerTest, EveryTenthMissingIsTenPercentLost) {
  // GIVEN seqs 1..1000 with every multiple of 10 missing, then 1001
  SequenceTracker t;
  for (std::uint64_t seq = 1; seq <= 1001; ++seq) {
    if (seq % 10 != 0) t.Observe(seq);
  }
  // THEN 100 lost out of 1001 expected
  EXPECT_EQ(t.lost(), 100U);
  EXPECT_EQ(t.received(), 901U);
  EXPECT_NEAR(t.loss_fraction(), 100.0 / 1001.0, kFractionTol);
}

TEST(SequenceTrackerTest, DuplicatesRestartsAndZeroAreCountedApart) {
  // GIVEN 1 2 3, a repeated 3, an old 2, a restart at 1, then 2, and an invalid 0
  SequenceTracker t;
  for (const std::uint64_t seq : {1, 2, 3}) EXPECT_NE(t.Observe(seq), SequenceTracker::Verdict::kGap);
  EXPECT_EQ(t.Observe(3), SequenceTracker::Verdict::kDuplicateOrOld);
  EXPECT_EQ(t.Observe(2), SequenceTracker::Verdict::kDuplicateOrOld);
  EXPECT_EQ(t.Observe(1), SequenceTracker::Verdict::kRestart);
  EXPECT_EQ(t.Observe(2), SequenceTracker::Verdict::kInOrder);
  EXPECT_EQ(t.Observe(0), SequenceTracker::Verdict::kInvalid);
  // THEN nothing counts as lost, and each oddity has its own count
  EXPECT_EQ(t.lost(), 0U);
  EXPECT_EQ(t.duplicates_or_old(), 2U);
  EXPECT_EQ(t.restarts(), 1U);
  EXPECT_EQ(t.invalid(), 1U);
  EXPECT_EQ(t.received(), 5U);
}

TEST(SequenceTrackerTest, FirstSampleMayStartAnywhere) {
  // GIVEN a monitor that joins late (first seq 500) THEN the seqs before it are not lost
  SequenceTracker t;
  EXPECT_EQ(t.Observe(500), SequenceTracker::Verdict::kFirst);
  EXPECT_EQ(t.Observe(503), SequenceTracker::Verdict::kGap);
  EXPECT_EQ(t.lost(), 2U);
  // and they are counted apart: the writer's 499 before the first one received
  EXPECT_EQ(t.before_first(), 499U);
  // and a restart (seq 1) adds none
  EXPECT_EQ(t.Observe(1), SequenceTracker::Verdict::kRestart);
  EXPECT_EQ(t.before_first(), 499U);
}

}  // namespace
}  // namespace adcs::monitor
