#pragma once
/// @file
/// The live one-screen summary (refreshed about once a second): one line per topic (window
/// rate, received, lost, deadline misses, age and jitter p50/p99/max [µs]), one per process
/// (scheduling, cycles, overruns, wake-up latency and execution time [µs]) and the end-to-end
/// hops. Plain text; `ansi` prepends cursor-home + clear-screen for a terminal.

#include <string>

#include "adcs/monitor/monitor_stats.h"
#include "adcs/monitor/report_json.h"

namespace adcs::monitor {

std::string RenderSummary(const MonitorStats& stats, const ReaderCounters& readers,
                          const std::array<double, kStreamCount>& window_rates_hz, double t_s,
                          bool ansi);

}  // namespace adcs::monitor
