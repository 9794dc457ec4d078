#include "adcs/monitor/log_histogram.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace adcs::monitor {
namespace {

constexpr std::uint64_t kLinear = LogHistogram::kLinearBuckets;
constexpr std::uint64_t kHalf = LogHistogram::kHalf;
constexpr int kBits = LogHistogram::kSubBucketBits;

}  // namespace

std::size_t LogHistogram::BucketOf(std::int64_t value_ns) noexcept {
  const auto v = static_cast<std::uint64_t>(value_ns);
  if (v < kLinear) return static_cast<std::size_t>(v);
  // m = floor(log2 v) >= kBits; the top kBits bits of v pick the sub-bucket in [kHalf, kLinear).
  const int m = 63 - std::countl_zero(v);
  const int shift = m - (kBits - 1);
  const std::uint64_t top = v >> shift;
  return static_cast<std::size_t>(kLinear + static_cast<std::uint64_t>(m - kBits) * kHalf +
                                  (top - kHalf));
}

std::int64_t LogHistogram::BucketLower(std::size_t index) noexcept {
  if (index < kLinear) return static_cast<std::int64_t>(index);
  const std::uint64_t above = index - kLinear;
  const int m = kBits + static_cast<int>(above / kHalf);
  const std::uint64_t top = kHalf + above % kHalf;
  return static_cast<std::int64_t>(top << (m - (kBits - 1)));
}

std::int64_t LogHistogram::BucketUpper(std::size_t index) noexcept {
  if (index < kLinear) return static_cast<std::int64_t>(index);
  const int m = kBits + static_cast<int>((index - kLinear) / kHalf);
  return BucketLower(index) + (std::int64_t{1} << (m - (kBits - 1))) - 1;
}

void LogHistogram::Record(std::int64_t value_ns) noexcept {
  ++count_;
  min_ = std::min(min_, value_ns);
  max_ = std::max(max_, value_ns);
  sum_ += static_cast<long double>(value_ns);
  if (value_ns < 0) {
    ++negative_;
    ++buckets_[0];
  } else if (value_ns > kMaxTrackedNs) {
    ++overflow_;
  } else {
    ++buckets_[BucketOf(value_ns)];
  }
}

void LogHistogram::Merge(const LogHistogram& other) noexcept {
  for (std::size_t i = 0; i < kBucketCount; ++i) buckets_[i] += other.buckets_[i];
  count_ += other.count_;
  overflow_ += other.overflow_;
  negative_ += other.negative_;
  min_ = std::min(min_, other.min_);
  max_ = std::max(max_, other.max_);
  sum_ += other.sum_;
}

void LogHistogram::Reset() noexcept { *this = LogHistogram{}; }

double LogHistogram::mean() const noexcept {
  return count_ == 0 ? 0.0 : static_cast<double>(sum_ / static_cast<long double>(count_));
}

std::int64_t LogHistogram::Percentile(double q) const noexcept {
  if (count_ == 0) return 0;
  const double clamped = std::clamp(q, 0.0, 1.0);
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(clamped * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kBucketCount; ++i) {
    seen += buckets_[i];
    if (seen >= rank) return std::clamp(BucketUpper(i), min(), max());
  }
  return max();  // the rank lies in the overflow bucket: the exact max is the honest answer
}

}  // namespace adcs::monitor
