#pragma once
/// @file
/// A streaming histogram of non-negative integer values (durations in ns) with fixed memory:
/// log-linear buckets in the manner of HdrHistogram. Values below 2^kSubBucketBits (128 ns) get
/// one bucket each (exact); above, every power-of-two range [2^m, 2^(m+1)) is split into 64
/// equal buckets, so a bucket is at most 1/64 of its lower bound wide. Counts are exact.
///
/// Percentile error bound: a reported percentile is the highest value of the bucket that holds
/// the requested rank, clamped to the exact min/max. It is never below the true nearest-rank
/// value and at most 1/64 (1.5625 %) above it, or exact below 128 ns.
///
/// Range: values up to kMaxTrackedNs (2^41 − 1 ns ≈ 36.6 min). Larger values are counted in an
/// overflow bucket (never dropped; a percentile that lands there reports the exact max).
/// Negative values (a clock that went backwards, skewed hosts) are counted separately as
/// `negative` and recorded as 0.
///
/// Memory: 2304 buckets of 8 bytes (18 KiB), allocated once at construction; Record never
/// allocates.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace adcs::monitor {

class LogHistogram {
 public:
  static constexpr int kSubBucketBits = 7;
  /// Highest power of two tracked: values < 2^(kMaxMagnitude + 1).
  static constexpr int kMaxMagnitude = 40;
  static constexpr std::int64_t kMaxTrackedNs = (std::int64_t{1} << (kMaxMagnitude + 1)) - 1;
  static constexpr std::size_t kLinearBuckets = std::size_t{1} << kSubBucketBits;
  static constexpr std::size_t kHalf = kLinearBuckets / 2;
  static constexpr std::size_t kBucketCount =
      kLinearBuckets + static_cast<std::size_t>(kMaxMagnitude + 1 - kSubBucketBits) * kHalf;
  /// Relative width of the widest bucket above the linear range.
  static constexpr double kRelativeError = 1.0 / static_cast<double>(kHalf);

  /// Counts one value [ns]. Never allocates, never throws.
  void Record(std::int64_t value_ns) noexcept;
  /// Adds every count of `other` (same layout).
  void Merge(const LogHistogram& other) noexcept;
  /// Forgets everything.
  void Reset() noexcept;

  /// Nearest-rank percentile, q in [0, 1] (clamped): the highest value of the bucket holding
  /// rank ceil(q·N), clamped to [min, max]. 0 when empty. See the file comment for the bound.
  std::int64_t Percentile(double q) const noexcept;

  std::uint64_t count() const noexcept { return count_; }
  std::uint64_t overflow() const noexcept { return overflow_; }
  std::uint64_t negative() const noexcept { return negative_; }
  /// Exact extremes of the values recorded [ns] (negative values included); 0 when empty.
  std::int64_t min() const noexcept { return count_ == 0 ? 0 : min_; }
  std::int64_t max() const noexcept { return count_ == 0 ? 0 : max_; }
  /// Exact mean [ns] (sum kept as long double); 0 when empty.
  double mean() const noexcept;

  /// Bucket i's value range [lower, upper] [ns], i < kBucketCount.
  static std::int64_t BucketLower(std::size_t index) noexcept;
  static std::int64_t BucketUpper(std::size_t index) noexcept;
  /// Bucket of a value in [0, kMaxTrackedNs].
  static std::size_t BucketOf(std::int64_t value_ns) noexcept;
  std::uint64_t bucket_count(std::size_t index) const noexcept { return buckets_[index]; }

  /// Bytes this histogram occupies; a constant of the type.
  static constexpr std::size_t MemoryBytes() noexcept { return sizeof(LogHistogram); }

 private:
  std::array<std::uint64_t, kBucketCount> buckets_{};
  std::uint64_t count_{0};
  std::uint64_t overflow_{0};
  std::uint64_t negative_{0};
  std::int64_t min_{std::numeric_limits<std::int64_t>::max()};
  std::int64_t max_{std::numeric_limits<std::int64_t>::min()};
  long double sum_{0.0L};
};

}  // namespace adcs::monitor
