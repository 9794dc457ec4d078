#include "adcs/monitor/summary_screen.h"

#include <cstdio>

namespace adcs::monitor {
namespace {

// p50 / p99 / max of a histogram in µs, one decimal.
std::string Triple(const LogHistogram& h) {
  if (h.count() == 0) return "-";
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.1f / %.1f / %.1f", static_cast<double>(h.Percentile(0.5)) / 1e3,
                static_cast<double>(h.Percentile(0.99)) / 1e3, static_cast<double>(h.max()) / 1e3);
  return buf;
}

// Triple, or "not comparable" when the figure's two clocks do not compare (clock_plan.h).
std::string TripleIf(const LogHistogram& h, bool comparable) {
  return comparable ? Triple(h) : "not comparable";
}

std::string Us(std::int64_t ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", static_cast<double>(ns) / 1e3);
  return buf;
}

void Line(std::string& out, const char* format, auto... args) {
  char buf[320];
  std::snprintf(buf, sizeof buf, format, args...);
  out += buf;
  out += '\n';
}

}  // namespace

std::string RenderSummary(const MonitorStats& stats, const ReaderCounters& readers,
                          const std::array<double, kStreamCount>& rates, double t_s, bool ansi) {
  std::string out = ansi ? "\x1b[H\x1b[2J" : "";
  const auto& o = stats.options();
  Line(out, "adcs-hil monitor  t=%.1f s  satellite %u  nominal %.0f Hz  age clock %s  ring drops %llu",
       t_s, o.satellite_id, o.rate_hz, o.age_clock == AgeClock::kMonotonic ? "MONOTONIC" : "REALTIME",
       static_cast<unsigned long long>(readers.ring_dropped));
  Line(out, "%-12s %8s %9s %14s %7s  %-26s %-26s", "topic", "rate[Hz]", "received", "lost",
       "dl-miss", "age p50/p99/max [us]", "jitter p50/p99/max [us]");
  for (std::size_t i = 0; i < kStreamCount; ++i) {
    const auto t = static_cast<Topic>(i);
    const TopicStats& s = stats.topic(t);
    char lost[48];
    std::snprintf(lost, sizeof lost, "%llu (%.1f%%)",
                  static_cast<unsigned long long>(s.sequence().lost()),
                  100.0 * s.sequence().loss_fraction());
    Line(out, "%-12s %8.1f %9llu %14s %7llu  %-26s %-26s", TopicLabel(t), rates[i],
         static_cast<unsigned long long>(s.sequence().received()), lost,
         static_cast<unsigned long long>(readers.deadline_misses[i]),
         TripleIf(s.age(), stats.Comparable(stats.WriterOf(t), "monitor",
                                            o.age_clock == AgeClock::kRealtime)).c_str(),
         Triple(s.jitter()).c_str());
  }
  Line(out, "%-12s %-13s %9s %9s %7s  %-26s %-26s", "process", "sched", "cycles", "overruns",
       "dl-miss", "wake p50/p99/max [us]", "exec p50/p99/max [us]");
  for (std::size_t i = 0; i < stats.processes().size(); ++i) {
    const ProcessTiming& p = stats.processes().at(i);
    const LoopTimingEvent& l = p.last;
    char sched[32];
    std::snprintf(sched, sizeof sched, "%s %d", l.sched_policy == 1 ? "FIFO" : "OTHER",
                  l.sched_priority);
    const std::string wake = Us(l.wake_p50_ns) + " / " + Us(l.wake_p99_ns) + " / " + Us(p.wake_max.max());
    const std::string exec = Us(l.exec_p50_ns) + " / " + Us(l.exec_p99_ns) + " / " + Us(p.exec_max.max());
    Line(out, "%-12s %-13s %9llu %9llu %7llu  %-26s %-26s", p.process.c_str(), sched,
         static_cast<unsigned long long>(l.cycles), static_cast<unsigned long long>(l.overruns),
         static_cast<unsigned long long>(l.deadline_misses), wake.c_str(), exec.c_str());
  }
  if (stats.processes().size() == 0) Line(out, "%-12s (no loop-timing samples yet)", "-");
  const EndToEnd& e = stats.end_to_end();
  Line(out, "end to end p50/p99/max [us]: sensor->cmd made %s | sensor->cmd seen %s | "
       "unanswered %llu safe-mode %llu",
       TripleIf(e.sensor_to_command_made(), stats.Comparable("plant_sim", "controller", false)).c_str(),
       TripleIf(e.sensor_to_command_seen(), stats.Comparable("plant_sim", "monitor", false)).c_str(),
       static_cast<unsigned long long>(e.unanswered_commands()),
       static_cast<unsigned long long>(e.safe_mode_commands()));
  Line(out, "  cmd->frame %s | frame->telemetry %s | cmd->telemetry %s | sensor->telemetry %s | "
       "telemetry answering nothing %llu older %llu, cmds overtaken %llu",
       TripleIf(e.command_to_frame(), stats.Comparable("controller", "wheel_bridge", false)).c_str(),
       Triple(e.frame_to_telemetry()).c_str(),
       TripleIf(e.command_to_telemetry(),
                stats.Comparable("controller", stats.WriterOf(Topic::kWheelTelemetry), false)).c_str(),
       TripleIf(e.sensor_to_telemetry(),
                stats.Comparable("plant_sim", stats.WriterOf(Topic::kWheelTelemetry), false)).c_str(),
       static_cast<unsigned long long>(e.telemetry_answering_nothing()),
       static_cast<unsigned long long>(e.telemetry_answering_older()),
       static_cast<unsigned long long>(e.commands_overtaken()));
  const LoopClocks& c = stats.loop_clocks();
  Line(out, "loop round trip p50/p99/max [us] %s (plant's clock) | controller dwell %s | "
       "controller clock offset %s +- %s us (%llu receipts)", Triple(c.round_trip()).c_str(),
       Triple(c.controller_dwell()).c_str(), c.receipts() ? Us(c.offset_ns()).c_str() : "-",
       c.receipts() ? Us(c.offset_uncertainty_ns()).c_str() : "-",
       static_cast<unsigned long long>(c.receipts()));
  const BusView& b = stats.bus();
  if (b.seen()) {
    Line(out, "wheel bus %s  error frames %llu  bus-off %llu  dropped on write %llu  "
         "rejected %llu  state changes %llu", BusStateLabel(b.state()),
         static_cast<unsigned long long>(b.last().bus_error_frames),
         static_cast<unsigned long long>(b.last().bus_off_episodes),
         static_cast<unsigned long long>(b.last().frames_dropped_on_write),
         static_cast<unsigned long long>(b.last().frames_rejected),
         static_cast<unsigned long long>(b.changes()));
  } else {
    Line(out, "wheel bus -  (no telemetry from a bus: model wheels or no bridge)");
  }
  return out;
}

}  // namespace adcs::monitor
