#pragma once
/// @file
/// The statistics of one topic's sample stream as the monitor receives it: rate, inter-arrival
/// time and jitter, sample age, lost samples (sequence gaps, tracked per writer: up to
/// kMaxWriters writers, further ones share the last slot). Fixed memory: three streaming
/// histograms plus an optional raw-sample buffer reserved once (raw_limit rows).

#include <array>
#include <cstdint>
#include <vector>

#include "adcs/monitor/events.h"
#include "adcs/monitor/log_histogram.h"
#include "adcs/monitor/sequence_tracker.h"

namespace adcs::monitor {

/// Which clock a sample's age is measured on.
enum class AgeClock : std::uint8_t {
  /// rx CLOCK_MONOTONIC − source CLOCK_MONOTONIC: exact, writer and monitor on one host only.
  kMonotonic,
  /// rx CLOCK_REALTIME − source CLOCK_REALTIME: across hosts, as good as their clock sync.
  kRealtime,
};

const char* Describe(AgeClock clock) noexcept;

/// Percentiles of one histogram for reports [ns].
struct Distribution {
  std::uint64_t count{0};
  std::int64_t min_ns{0};
  std::int64_t p50_ns{0};
  std::int64_t p99_ns{0};
  std::int64_t p999_ns{0};
  std::int64_t max_ns{0};
  double mean_ns{0.0};
  std::uint64_t overflow{0};
  std::uint64_t negative{0};
};
Distribution Summarize(const LogHistogram& histogram) noexcept;

/// One raw sample row (kept only up to raw_limit).
struct RawSample {
  std::uint64_t seq{0};
  std::int64_t rx_mono_ns{0};
  std::int64_t age_ns{0};
  std::int64_t interarrival_ns{0};
};

class TopicStats {
 public:
  static constexpr std::size_t kMaxWriters = 4;

  /// @param nominal_period_ns  the writer's period [ns] for the jitter; 0 = unknown (the jitter
  ///                           is then measured against the running mean inter-arrival time).
  /// @param raw_limit          raw samples to keep (0 = none); reserved here, never grown.
  TopicStats(std::int64_t nominal_period_ns, AgeClock clock, std::size_t raw_limit);

  /// Accounts one received sample. Never allocates.
  void Observe(const SampleEvent& event) noexcept;
  /// Counts a sample of another satellite (it is not observed otherwise).
  void CountWrongSatellite() noexcept { ++wrong_satellite_; }

  /// Rate over the whole run [Hz] (received − 1 intervals over the first-to-last span).
  double rate_hz() const noexcept;
  /// Rate since the previous call [Hz]; starts a new window at now_mono_ns.
  double TakeWindowRate(std::int64_t now_mono_ns) noexcept;

  /// Sequence counts summed over the writers seen.
  SequenceTracker sequence() const noexcept;
  /// Writers seen so far (at most kMaxWriters).
  std::size_t writers() const noexcept { return writer_count_; }
  const LogHistogram& interarrival() const noexcept { return interarrival_; }
  /// |inter-arrival − nominal period| [ns].
  const LogHistogram& jitter() const noexcept { return jitter_; }
  /// receive time − source stamp [ns] on the chosen clock.
  const LogHistogram& age() const noexcept { return age_; }
  const std::vector<RawSample>& raw() const noexcept { return raw_; }
  std::uint64_t wrong_satellite() const noexcept { return wrong_satellite_; }
  std::int64_t nominal_period_ns() const noexcept { return nominal_period_ns_; }
  /// Bytes held (histograms + the reserved raw buffer): constant after construction.
  std::size_t MemoryBytes() const noexcept;

 private:
  std::int64_t nominal_period_ns_;
  AgeClock clock_;
  std::size_t raw_limit_;
  struct WriterSequence {
    std::uint64_t writer_id{0};
    SequenceTracker sequence;
  };
  SequenceTracker& SequenceOf(std::uint64_t writer_id) noexcept;
  std::array<WriterSequence, kMaxWriters> writers_{};
  std::size_t writer_count_{0};
  LogHistogram interarrival_;
  LogHistogram jitter_;
  LogHistogram age_;
  std::vector<RawSample> raw_;
  std::uint64_t wrong_satellite_{0};
  std::int64_t first_rx_ns_{0};
  std::int64_t last_rx_ns_{0};
  std::uint64_t window_count_{0};
  std::int64_t window_start_ns_{0};
};

}  // namespace adcs::monitor
