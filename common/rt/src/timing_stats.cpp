#include "adcs/rt/timing_stats.h"

#include <algorithm>
#include <cmath>

namespace adcs::rt {

std::int64_t Percentile(std::vector<std::int64_t>& samples, double q) {
  if (samples.empty()) return 0;
  std::sort(samples.begin(), samples.end());
  // Nearest rank: the smallest value with at least q of the samples at or below it.
  const double rank = std::ceil(q * static_cast<double>(samples.size()));
  const auto index = static_cast<std::size_t>(std::max(rank, 1.0)) - 1;
  return samples[std::min(index, samples.size() - 1)];
}

Percentiles Summarize(std::vector<std::int64_t>& samples) {
  Percentiles p;
  if (samples.empty()) return p;
  p.last_ns = samples.back();
  p.count = samples.size();
  p.p50_ns = Percentile(samples, 0.50);
  p.p99_ns = Percentile(samples, 0.99);
  p.p999_ns = Percentile(samples, 0.999);
  p.max_ns = samples.back();
  return p;
}

TimingStats::TimingStats(std::size_t expected_cycles) {
  run_latency_.reserve(expected_cycles);
  run_exec_.reserve(expected_cycles);
}

void TimingStats::Add(const CycleRecord& record) {
  window_latency_.push_back(record.wake_latency_ns);
  window_exec_.push_back(record.exec_ns);
  run_latency_.push_back(record.wake_latency_ns);
  run_exec_.push_back(record.exec_ns);
  window_overruns_ += record.overruns;
  run_overruns_ += record.overruns;
}

TimingStats::Window TimingStats::TakeWindow() {
  Window w;
  w.cycles = window_latency_.size();
  w.overruns = window_overruns_;
  w.wake_latency = Summarize(window_latency_);
  w.exec = Summarize(window_exec_);
  window_latency_.clear();
  window_exec_.clear();
  window_overruns_ = 0;
  return w;
}

TimingStats::Window TimingStats::Run() const {
  std::vector<std::int64_t> latency = run_latency_;
  std::vector<std::int64_t> exec = run_exec_;
  Window w;
  w.cycles = latency.size();
  w.overruns = run_overruns_;
  w.wake_latency = Summarize(latency);
  w.exec = Summarize(exec);
  return w;
}

}  // namespace adcs::rt
