#include "adcs/dds/timing_reporter.h"
#include "adcs/idl/topics.h"

#include <spdlog/spdlog.h>

#include "adcs/rt/clock.h"

namespace adcs::dds {
namespace {

nlohmann::json ToJson(const rt::Percentiles& p) {
  return {{"p50", p.p50_ns}, {"p99", p.p99_ns}, {"p999", p.p999_ns}, {"max", p.max_ns},
          {"count", p.count}};
}

}  // namespace

TimingReporter::TimingReporter(Participant& participant, std::string process,
                               std::uint32_t satellite_id, std::int64_t period_ns,
                               std::size_t expected_cycles)
    : process_(std::move(process)),
      satellite_id_(satellite_id),
      period_ns_(period_ns),
      stats_(expected_cycles),
      writer_(participant, idl::kLoopTimingTopic, adcs::idl::qos::kTimingWriter) {}

void TimingReporter::Drain(rt::CyclicLoop::Ring& ring) {
  while (const auto record = ring.TryPop()) stats_.Add(*record);
}

void TimingReporter::Report(std::uint64_t deadline_misses) {
  const rt::TimingStats::Window w = stats_.TakeWindow();
  cycles_ += w.cycles;
  overruns_ += w.overruns;
  if (w.overruns > 0) {
    spdlog::warn("{}: {} overrun(s) in the last second at {:.1f} Hz; longest cycle {:.1f} us",
                 process_, w.overruns, 1e9 / static_cast<double>(period_ns_),
                 static_cast<double>(w.exec.max_ns) * 1e-3);
  }
  spdlog::debug("{}: {} cycles, wake latency p50 {:.1f} us p99 {:.1f} us max {:.1f} us, "
                "exec p50 {:.1f} us max {:.1f} us", process_, w.cycles,
                static_cast<double>(w.wake_latency.p50_ns) * 1e-3,
                static_cast<double>(w.wake_latency.p99_ns) * 1e-3,
                static_cast<double>(w.wake_latency.max_ns) * 1e-3,
                static_cast<double>(w.exec.p50_ns) * 1e-3, static_cast<double>(w.exec.max_ns) * 1e-3);
  sample_.satellite_id(satellite_id_);
  sample_.process(process_);
  sample_.stamp().seq(++seq_);
  sample_.stamp().mono_ns(rt::NowNs());
  sample_.stamp().real_ns(rt::RealNowNs());
  sample_.period_ns(period_ns_);
  sample_.sched_policy(rt_.policy);
  sample_.sched_priority(rt_.priority);
  sample_.cycles(cycles_);
  sample_.overruns(overruns_);
  sample_.deadline_misses(deadline_misses);
  sample_.wake_latency_last_ns(w.wake_latency.last_ns);
  sample_.wake_latency_p50_ns(w.wake_latency.p50_ns);
  sample_.wake_latency_p99_ns(w.wake_latency.p99_ns);
  sample_.wake_latency_max_ns(w.wake_latency.max_ns);
  sample_.exec_last_ns(w.exec.last_ns);
  sample_.exec_p50_ns(w.exec.p50_ns);
  sample_.exec_p99_ns(w.exec.p99_ns);
  sample_.exec_max_ns(w.exec.max_ns);
  writer_.Write(sample_);
}

nlohmann::json TimingReporter::RunJson(std::uint64_t ring_dropped) const {
  const rt::TimingStats::Window run = stats_.Run();
  return {{"period_ns", period_ns_},   {"cycles", run.cycles},
          {"overruns", run.overruns},  {"wake_latency_ns", ToJson(run.wake_latency)},
          {"exec_ns", ToJson(run.exec)}, {"sched", rt_.Describe()},
          {"memory_locked", rt_.memory_locked}, {"timer_slack_ns", rt_.timer_slack_ns},
          {"fair_slice_ns", rt_.fair_slice_ns}, {"ring_dropped", ring_dropped}};
}

}  // namespace adcs::dds
