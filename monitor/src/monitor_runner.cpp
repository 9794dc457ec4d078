#include "adcs/monitor/monitor_runner.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "adcs/monitor/summary_screen.h"
#include "adcs/rt/clock.h"

namespace adcs::monitor {
namespace {

std::FILE* OpenCsv(const std::string& path, const char* header) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot open '" + path + "' for writing");
  std::fprintf(f, "%s\n", header);
  return f;
}

}  // namespace

std::size_t Drain(MonitorNode& node, MonitorStats& stats, std::FILE* timing_csv,
                  std::int64_t start_mono_ns) {
  std::size_t consumed = 0;
  for (std::size_t i = 0; i < kStreamCount; ++i) {
    const auto topic = static_cast<Topic>(i);
    while (const auto event = node.ring(topic).TryPop()) {
      stats.Observe(topic, *event);
      ++consumed;
    }
  }
  while (const auto event = node.timing_ring().TryPop()) {
    stats.Observe(*event);
    if (timing_csv != nullptr) {
      WriteLoopTimingCsvRow(timing_csv,
                            static_cast<double>(event->sample.rx_mono_ns - start_mono_ns) / 1e9,
                            *event);
    }
    ++consumed;
  }
  while (const auto event = node.receipt_ring().TryPop()) {
    stats.Observe(*event);
    ++consumed;
  }
  return consumed;
}

ReaderCounters CountersOf(const MonitorNode& node) {
  ReaderCounters c;
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    c.deadline_misses_total[i] = node.deadline_misses(static_cast<Topic>(i));
    c.deadline_misses[i] = c.deadline_misses_total[i];
    c.matched[i] = node.matched(static_cast<Topic>(i));
  }
  c.ring_dropped = node.ring_dropped();
  return c;
}

ReaderCounters MatchedDeadlineMisses::Update(ReaderCounters raw) noexcept {
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    const std::uint64_t delta = raw.deadline_misses_total[i] - last_total_[i];
    if (raw.matched[i] > 0) matched_[i] += delta;
    last_total_[i] = raw.deadline_misses_total[i];
    raw.deadline_misses[i] = matched_[i];
  }
  return raw;
}

MonitorRunner::MonitorRunner(MonitorNode& node, const MonitorStatsOptions& stats,
                             const RunnerOptions& options)
    : node_(node), stats_(stats), options_(options) {
  std::filesystem::create_directories(options.out_dir);
  ansi_ = options.screen == ScreenMode::kAnsi ||
          (options.screen == ScreenMode::kAuto && isatty(STDOUT_FILENO) == 1);
  topics_csv_ = OpenCsv(options.out_dir + "/monitor_topics.csv", TopicsCsvHeader());
  try {
    timing_csv_ = OpenCsv(options.out_dir + "/monitor_loop_timing.csv", LoopTimingCsvHeader());
  } catch (...) {
    std::fclose(topics_csv_);
    throw;
  }
}

MonitorRunner::~MonitorRunner() {
  if (topics_csv_ != nullptr) std::fclose(topics_csv_);
  if (timing_csv_ != nullptr) std::fclose(timing_csv_);
}

void MonitorRunner::Tick(std::int64_t now_ns) {
  std::array<double, kStreamCount> rates{};
  for (std::size_t i = 0; i < kStreamCount; ++i) {
    rates[i] = stats_.topic(static_cast<Topic>(i)).TakeWindowRate(now_ns);
  }
  const ReaderCounters counters = misses_.Update(CountersOf(node_));
  const double t_s = static_cast<double>(now_ns - start_ns_) / 1e9;
  WriteTopicsCsvRows(topics_csv_, t_s, stats_, counters, rates);
  std::fflush(topics_csv_);
  std::fflush(timing_csv_);
  if (options_.screen == ScreenMode::kQuiet) return;
  const std::string screen = RenderSummary(stats_, counters, rates, t_s, ansi_);
  std::fwrite(screen.data(), 1, screen.size(), stdout);
  if (!ansi_) std::fputc('\n', stdout);
  std::fflush(stdout);
}

nlohmann::json MonitorRunner::Run(const std::atomic<bool>& stop) {
  start_ns_ = rt::NowNs();
  const std::int64_t end_ns =
      options_.duration_s > 0.0
          ? start_ns_ + static_cast<std::int64_t>(options_.duration_s * 1e9)
          : INT64_MAX;
  const std::int64_t drain_ns = std::int64_t{options_.drain_period_ms} * 1'000'000;
  std::int64_t next_tick_ns = start_ns_ + rt::kNsPerSecond;
  std::int64_t next_drain_ns = start_ns_;
  while (!stop.load(std::memory_order_relaxed)) {
    next_drain_ns += drain_ns;
    rt::SleepUntil(next_drain_ns);
    Drain(node_, stats_, timing_csv_, start_ns_);
    const std::int64_t now = rt::NowNs();
    if (now >= next_tick_ns) {
      Tick(now);
      next_tick_ns += rt::kNsPerSecond;
    }
    if (now >= end_ns) break;
    if (now > next_drain_ns + drain_ns) next_drain_ns = now;  // behind: do not burst
  }
  Drain(node_, stats_, timing_csv_, start_ns_);
  const double duration_s = static_cast<double>(rt::NowNs() - start_ns_) / 1e9;
  const nlohmann::json summary = SummaryJson(stats_, misses_.Update(CountersOf(node_)), duration_s);
  std::ofstream(options_.out_dir + "/monitor_summary.json") << summary.dump(2) << '\n';
  WriteHistogramsCsv(stats_, options_.out_dir + "/monitor_histograms.csv");
  if (stats_.options().raw_limit > 0) WriteRawCsv(stats_, options_.out_dir + "/monitor_raw.csv");
  spdlog::info("monitor: {:.1f} s, summary in {}/monitor_summary.json", duration_s,
               options_.out_dir);
  return summary;
}

}  // namespace adcs::monitor
