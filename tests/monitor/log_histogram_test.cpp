#include "adcs/monitor/log_histogram.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "allocation_counter.h"

namespace adcs::monitor {
namespace {

// Nearest-rank percentile of sorted values (the exact reference).
std::int64_t ExactPercentile(const std::vector<std::int64_t>& sorted, double q) {
  const auto rank = static_cast<std::size_t>(std::max(1.0, std::ceil(q * static_cast<double>(sorted.size()))));
  return sorted[rank - 1];
}

TEST(LogHistogramTest, BucketsTileTheRangeWithoutGaps) {
  // GIVEN the bucket layout WHEN walking every bucket THEN each starts one past the previous end
  // and each value maps back to its own bucket.
  for (std::size_t i = 1; i < LogHistogram::kBucketCount; ++i) {
    ASSERT_EQ(LogHistogram::BucketLower(i), LogHistogram::BucketUpper(i - 1) + 1) << "bucket " << i;
    ASSERT_EQ(LogHistogram::BucketOf(LogHistogram::BucketLower(i)), i);
    ASSERT_EQ(LogHistogram::BucketOf(LogHistogram::BucketUpper(i)), i);
  }
  EXPECT_EQ(LogHistogram::BucketUpper(LogHistogram::kBucketCount - 1), LogHistogram::kMaxTrackedNs);
}

TEST(LogHistogramTest, PercentilesWithinDocumentedBoundOfExactNearestRank) {
  // GIVEN 200000 log-normal latencies around 60 us with a heavy tail (fixed seed)
  std::mt19937_64 rng(20261213);
  std::lognormal_distribution<double> latency_ns(std::log(60e3), 1.2);
  LogHistogram h;
  std::vector<std::int64_t> values;
  for (int i = 0; i < 200000; ++i) {
    const auto v = static_cast<std::int64_t>(latency_ns(rng));
    values.push_back(v);
    h.Record(v);
  }
  std::sort(values.begin(), values.end());
  // WHEN asking for percentiles THEN each is >= the exact value and <= exact * (1 + 1/64)
  for (const double q : {0.0, 0.01, 0.5, 0.9, 0.99, 0.999, 0.9999, 1.0}) {
    const auto exact = ExactPercentile(values, q);
    const auto got = h.Percentile(q);
    EXPECT_GE(got, exact) << "q=" << q;
    EXPECT_LE(static_cast<double>(got), static_cast<double>(exact) * (1.0 + LogHistogram::kRelativeError))
        << "q=" << q;
  }
  // AND count, min, max are exact
  EXPECT_EQ(h.count(), values.size());
  EXPECT_EQ(h.min(), values.front());
  EXPECT_EQ(h.max(), values.back());
}

TEST(LogHistogramTest, SmallValuesAreExact) {
  // GIVEN values 0..127 ns, each once WHEN asking the median THEN it is exactly the 64th value
  LogHistogram h;
  for (std::int64_t v = 0; v < 128; ++v) h.Record(v);
  EXPECT_EQ(h.Percentile(0.5), 63);
  EXPECT_EQ(h.Percentile(1.0), 127);
}

TEST(LogHistogramTest, OverflowAndNegativeValuesAreCountedNotDropped) {
  // GIVEN one value beyond the tracked range, one negative and two normal ones
  LogHistogram h;
  h.Record(1000);
  h.Record(2000);
  h.Record(LogHistogram::kMaxTrackedNs + 5);
  h.Record(-7);
  // THEN all four are counted, the overflow and the negative separately
  EXPECT_EQ(h.count(), 4U);
  EXPECT_EQ(h.overflow(), 1U);
  EXPECT_EQ(h.negative(), 1U);
  EXPECT_EQ(h.min(), -7);
  // AND a percentile landing in the overflow reports the exact max
  EXPECT_EQ(h.Percentile(1.0), LogHistogram::kMaxTrackedNs + 5);
}

TEST(LogHistogramTest, RecordNeverAllocates) {
  // GIVEN a histogram WHEN recording a million values THEN no heap allocation happened
  LogHistogram h;
  const adcs::test_support::AllocationCounter allocations;
  for (std::int64_t v = 0; v < 1'000'000; ++v) h.Record(v * 997);
  EXPECT_EQ(allocations.count(), 0);
  EXPECT_EQ(h.count(), 1'000'000U);
}

TEST(LogHistogramTest, EmptyHistogramReportsZeros) {
  const LogHistogram h;
  EXPECT_EQ(h.Percentile(0.99), 0);
  EXPECT_EQ(h.max(), 0);
  EXPECT_EQ(h.mean(), 0.0);
}

}  // namespace
}  // namespace adcs::monitor
