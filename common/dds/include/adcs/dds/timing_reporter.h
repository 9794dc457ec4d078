#pragma once
/// @file
/// The non-RT side of a periodic loop's timing: drains the loop's lock-free ring, logs at most
/// once a second (rate, wake-up latency, execution time, overruns) and publishes LoopTiming.
/// Everything here may allocate and block; it never runs on the RT thread.

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <string>

#include "adcs/dds/endpoints.h"
#include "adcs/idl/topics.h"
#include "adcs/rt/cyclic_loop.h"
#include "adcs/rt/timing_stats.h"

namespace adcs::dds {

class TimingReporter {
 public:
  /// Publishes on adcs/loop_timing as `process` of `satellite_id` with the timing_writer profile.
  TimingReporter(Participant& participant, std::string process, std::uint32_t satellite_id,
                 std::int64_t period_ns, std::size_t expected_cycles);

  /// Sets what the loop thread obtained (policy, priority) for the reports.
  void SetRtReport(const rt::RtReport& report) { rt_ = report; }
  /// Moves every waiting record out of the ring into the statistics.
  void Drain(rt::CyclicLoop::Ring& ring);
  /// Logs one line and publishes one LoopTiming sample for the window since the last call.
  /// `deadline_misses` is the loop's running total of input deadline misses.
  void Report(std::uint64_t deadline_misses);
  /// The whole run: {"period_ns", "cycles", "overruns", "wake_latency_ns": {p50, p99, p999,
  /// max}, "exec_ns": {...}, "sched": "SCHED_FIFO 80", "ring_dropped"}.
  nlohmann::json RunJson(std::uint64_t ring_dropped) const;

 private:
  std::string process_;
  std::uint32_t satellite_id_;
  std::int64_t period_ns_;
  rt::TimingStats stats_;
  rt::RtReport rt_;
  Writer<adcs::msg::LoopTimingPubSubType> writer_;
  adcs::msg::LoopTiming sample_;
  std::uint64_t cycles_{0};
  std::uint64_t overruns_{0};
  std::uint64_t seq_{0};
};

}  // namespace adcs::dds
