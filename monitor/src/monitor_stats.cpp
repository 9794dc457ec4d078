#include "adcs/monitor/monitor_stats.h"

#include "adcs/common/control_rate.h"

namespace adcs::monitor {

namespace {
TopicStats Make(double rate_hz, const MonitorStatsOptions& o) {
  return TopicStats(ControlPeriodNs(rate_hz), o.age_clock, o.raw_limit);
}
}  // namespace

MonitorStats::MonitorStats(const MonitorStatsOptions& options)
    : options_(options),
      topics_{Make(options.rate_hz, options), Make(options.rate_hz, options),
              Make(options.rate_hz, options), Make(options.rate_hz, options)},
      loop_clocks_(options.clocks.Between("plant_sim", "controller")) {}

void MonitorStats::Observe(Topic t, const SampleEvent& event) noexcept {
  if (static_cast<std::size_t>(t) >= kStreamCount) return;
  TopicStats& stats = topic(t);
  if (event.satellite_id != options_.satellite_id) {
    stats.CountWrongSatellite();
    return;
  }
  stats.Observe(event);
  switch (t) {
    case Topic::kAttitude: end_to_end_.ObserveAttitude(event); break;
    case Topic::kTorqueCommand: end_to_end_.ObserveCommand(event); break;
    case Topic::kWheelTelemetry:
      end_to_end_.ObserveTelemetry(event);
      bus_.Observe(event);
      break;
    default: break;
  }
}

void MonitorStats::Observe(const LoopTimingEvent& event) noexcept {
  // Loop timing is keyed by process too, each process with its own sequence: its statistics
  // are kept per process.
  if (event.sample.satellite_id != options_.satellite_id) {
    ++timing_wrong_satellite_;
    return;
  }
  processes_.Observe(event, options_.age_clock);
}

void MonitorStats::Observe(const ReceiptEvent& event) noexcept {
  if (event.satellite_id != options_.satellite_id) return;  // another satellite's loop
  loop_clocks_.Observe(event);
}

const char* MonitorStats::WriterOf(Topic t) const noexcept {
  switch (t) {
    case Topic::kTorqueCommand: return "controller";
    case Topic::kWheelTelemetry: return options_.bus_wheels ? "wheel_bridge" : "plant_sim";
    default: return "plant_sim";
  }
}

bool MonitorStats::Comparable(const std::string& a, const std::string& b, bool realtime) const {
  const ClockBasis basis = options_.clocks.Between(a, b);
  return basis == ClockBasis::kSameHost || (realtime && basis == ClockBasis::kSynchronised);
}

std::size_t MonitorStats::MemoryBytes() const noexcept {
  std::size_t bytes = sizeof(MonitorStats);
  for (const auto& t : topics_) bytes += t.MemoryBytes() - sizeof(TopicStats);
  return bytes;
}

}  // namespace adcs::monitor
