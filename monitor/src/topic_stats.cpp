#include "adcs/monitor/topic_stats.h"

#include <cstdlib>

namespace adcs::monitor {

const char* TopicLabel(Topic topic) noexcept {
  return topic < Topic::kCount ? idl::kObservedTopics[static_cast<std::size_t>(topic)].label : "?";
}

const char* Describe(AgeClock clock) noexcept {
  return clock == AgeClock::kMonotonic ? "CLOCK_MONOTONIC (writer and monitor on one host)"
                                       : "CLOCK_REALTIME (across hosts; as good as their sync)";
}

Distribution Summarize(const LogHistogram& h) noexcept {
  Distribution d;
  d.count = h.count();
  d.min_ns = h.min();
  d.p50_ns = h.Percentile(0.50);
  d.p99_ns = h.Percentile(0.99);
  d.p999_ns = h.Percentile(0.999);
  d.max_ns = h.max();
  d.mean_ns = h.mean();
  d.overflow = h.overflow();
  d.negative = h.negative();
  return d;
}

TopicStats::TopicStats(std::int64_t nominal_period_ns, AgeClock clock, std::size_t raw_limit)
    : nominal_period_ns_(nominal_period_ns), clock_(clock), raw_limit_(raw_limit) {
  raw_.reserve(raw_limit);
}

SequenceTracker& TopicStats::SequenceOf(std::uint64_t writer_id) noexcept {
  for (std::size_t i = 0; i < writer_count_; ++i) {
    if (writers_[i].writer_id == writer_id) return writers_[i].sequence;
  }
  if (writer_count_ < kMaxWriters) {
    writers_[writer_count_].writer_id = writer_id;
    return writers_[writer_count_++].sequence;
  }
  return writers_[kMaxWriters - 1].sequence;  // documented: further writers share the last slot
}

SequenceTracker TopicStats::sequence() const noexcept {
  SequenceTracker total;
  for (std::size_t i = 0; i < writer_count_; ++i) total.AddCounts(writers_[i].sequence);
  return total;
}

void TopicStats::Observe(const SampleEvent& e) noexcept {
  const SequenceTracker::Verdict verdict = SequenceOf(e.writer_id).Observe(e.seq);
  if (verdict == SequenceTracker::Verdict::kInvalid ||
      verdict == SequenceTracker::Verdict::kDuplicateOrOld) {
    return;  // counted by the tracker; its timing would distort the stream's
  }
  const std::int64_t age_ns = clock_ == AgeClock::kMonotonic ? e.rx_mono_ns - e.src_mono_ns
                                                             : e.rx_real_ns - e.src_real_ns;
  age_.Record(age_ns);
  std::int64_t interarrival_ns = 0;
  if (first_rx_ns_ == 0) {
    first_rx_ns_ = e.rx_mono_ns;
    window_start_ns_ = e.rx_mono_ns;
  } else {
    interarrival_ns = e.rx_mono_ns - last_rx_ns_;
    interarrival_.Record(interarrival_ns);
    // Without a nominal period the reference is the mean inter-arrival so far.
    const std::int64_t reference_ns =
        nominal_period_ns_ > 0 ? nominal_period_ns_
                               : static_cast<std::int64_t>(interarrival_.mean());
    jitter_.Record(std::llabs(interarrival_ns - reference_ns));
  }
  last_rx_ns_ = e.rx_mono_ns;
  ++window_count_;
  if (raw_.size() < raw_limit_) raw_.push_back({e.seq, e.rx_mono_ns, age_ns, interarrival_ns});
}

double TopicStats::rate_hz() const noexcept {
  const std::uint64_t n = interarrival_.count();
  if (n == 0 || last_rx_ns_ <= first_rx_ns_) return 0.0;
  return static_cast<double>(n) * 1e9 / static_cast<double>(last_rx_ns_ - first_rx_ns_);
}

double TopicStats::TakeWindowRate(std::int64_t now_mono_ns) noexcept {
  const std::int64_t span_ns = now_mono_ns - window_start_ns_;
  const double rate = (window_start_ns_ == 0 || span_ns <= 0)
                          ? 0.0
                          : static_cast<double>(window_count_) * 1e9 / static_cast<double>(span_ns);
  window_count_ = 0;
  window_start_ns_ = now_mono_ns;
  return rate;
}

std::size_t TopicStats::MemoryBytes() const noexcept {
  return sizeof(TopicStats) + raw_.capacity() * sizeof(RawSample);
}

}  // namespace adcs::monitor
