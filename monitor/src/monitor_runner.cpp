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

namespace {

// Moves every waiting event into `stats`; each LoopTiming event also becomes a row of the file
// `timing_file(event)` returns when that is not null.
template <typename Stats, typename TimingFile>
std::size_t DrainInto(MonitorNode& node, Stats& stats, TimingFile timing_file,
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
    if (std::FILE* f = timing_file(*event); f != nullptr) {
      WriteLoopTimingCsvRow(f, static_cast<double>(event->sample.rx_mono_ns - start_mono_ns) / 1e9,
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

}  // namespace

std::size_t Drain(MonitorNode& node, MonitorStats& stats, std::FILE* timing_csv,
                  std::int64_t start_mono_ns) {
  return DrainInto(node, stats, [timing_csv](const LoopTimingEvent&) { return timing_csv; },
                   start_mono_ns);
}

std::size_t Drain(MonitorNode& node, ConstellationStats& stats,
                  const std::vector<std::FILE*>& timing_csv, std::int64_t start_mono_ns) {
  const auto file_of = [&timing_csv](const LoopTimingEvent& e) -> std::FILE* {
    const std::uint32_t id = e.sample.satellite_id;
    return id >= 1 && id <= timing_csv.size() ? timing_csv[id - 1] : nullptr;
  };
  return DrainInto(node, stats, file_of, start_mono_ns);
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

ReaderCounters CountersOf(const MonitorNode& node, std::uint32_t id) {
  ReaderCounters c = CountersOf(node);
  for (std::size_t i = 0; i < kStreamCount; ++i) {
    c.deadline_misses_total[i] = node.satellite_deadline_misses(static_cast<Topic>(i), id);
    c.deadline_misses[i] = c.deadline_misses_total[i];
  }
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

MonitorRunner::MonitorRunner(MonitorNode& node, const MonitorStatsOptions& stats,
                             std::uint32_t satellites, const RunnerOptions& options)
    : node_(node), stats_(stats), options_(options) {
  constellation_ = std::make_unique<ConstellationStats>(stats, satellites);
  satellite_misses_.resize(satellites);
  scratch_ = std::make_unique<std::array<LogHistogram, 4>>();
  std::filesystem::create_directories(options.out_dir);
  ansi_ = options.screen == ScreenMode::kAnsi ||
          (options.screen == ScreenMode::kAuto && isatty(STDOUT_FILENO) == 1);
  satellite_timing_csv_.reserve(satellites);
  try {
    topics_csv_ = OpenCsv(options.out_dir + "/monitor_topics.csv", TopicsCsvHeader());
    for (std::uint32_t id = 1; id <= satellites; ++id) {
      const std::string dir = options.out_dir + "/satellite-" + std::to_string(id);
      std::filesystem::create_directories(dir);
      satellite_timing_csv_.push_back(OpenCsv(dir + "/monitor_loop_timing.csv", LoopTimingCsvHeader()));
    }
  } catch (...) {
    if (topics_csv_ != nullptr) std::fclose(topics_csv_);
    for (std::FILE* f : satellite_timing_csv_) std::fclose(f);
    throw;
  }
}

MonitorRunner::~MonitorRunner() {
  if (topics_csv_ != nullptr) std::fclose(topics_csv_);
  if (timing_csv_ != nullptr) std::fclose(timing_csv_);
  for (std::FILE* f : satellite_timing_csv_) std::fclose(f);
}

std::size_t MonitorRunner::DrainAll() {
  if (constellation_ != nullptr) {
    return Drain(node_, *constellation_, satellite_timing_csv_, start_ns_);
  }
  return Drain(node_, stats_, timing_csv_, start_ns_);
}

void MonitorRunner::TickSatellites(std::int64_t now_ns) {
  ConstellationStats& c = *constellation_;
  std::array<double, kStreamCount> rates{};
  std::vector<SatelliteRow> rows;
  rows.reserve(c.satellites());
  for (std::uint32_t id = 1; id <= c.satellites(); ++id) {
    for (std::size_t i = 0; i < kStreamCount; ++i) {
      rates[i] += c.satellite(id).topic(static_cast<Topic>(i)).TakeWindowRate(now_ns);
    }
    rows.push_back(RowOf(c, id, satellite_misses_[id - 1].Update(CountersOf(node_, id))));
  }
  const ReaderCounters counters = misses_.Update(CountersOf(node_));
  const double t_s = static_cast<double>(now_ns - start_ns_) / 1e9;
  // monitor_topics.csv: the totals, the distributions merged over the satellites.
  LogHistogram& age = (*scratch_)[0];
  LogHistogram& jitter = (*scratch_)[1];
  for (std::size_t i = 0; i < kStreamCount; ++i) {
    const auto t = static_cast<Topic>(i);
    age.Reset();
    jitter.Reset();
    std::uint64_t received = 0, lost = 0;
    for (std::uint32_t id = 1; id <= c.satellites(); ++id) {
      const TopicStats& s = c.satellite(id).topic(t);
      age.Merge(s.age());
      jitter.Merge(s.jitter());
      received += s.sequence().received();
      lost += s.sequence().lost();
    }
    WriteTopicsCsvRow(topics_csv_, t_s, t, received, lost, counters.deadline_misses[i], rates[i],
                      age, jitter);
  }
  std::fflush(topics_csv_);
  for (std::FILE* f : satellite_timing_csv_) std::fflush(f);
  if (options_.screen == ScreenMode::kQuiet) return;
  // The screen: monitor_satellites.csv's rows so far.
  if (ansi_) std::fputs("\033[H\033[2J", stdout);
  std::fprintf(stdout, "monitor: satellites 1..%u, t = %.1f s, ring drops %llu\n%s\n",
               c.satellites(), t_s, static_cast<unsigned long long>(counters.ring_dropped),
               SatellitesCsvHeader());
  for (const SatelliteRow& r : rows) WriteSatelliteCsvRow(stdout, r);
  WriteSatelliteCsvRow(stdout, TotalOf(c, rows, (*scratch_)[2], (*scratch_)[3]));
  if (!ansi_) std::fputc('\n', stdout);
  std::fflush(stdout);
}

nlohmann::json MonitorRunner::WriteSatellites(double duration_s) {
  const ConstellationStats& c = *constellation_;
  std::vector<SatelliteRow> rows;
  for (std::uint32_t id = 1; id <= c.satellites(); ++id) {
    const ReaderCounters counters = satellite_misses_[id - 1].Update(CountersOf(node_, id));
    const MonitorStats& s = c.satellite(id);
    const std::string dir = options_.out_dir + "/satellite-" + std::to_string(id);
    std::ofstream(dir + "/monitor_summary.json") << SummaryJson(s, counters, duration_s).dump(2) << '\n';
    WriteHistogramsCsv(s, dir + "/monitor_histograms.csv");
    if (s.options().raw_limit > 0) WriteRawCsv(s, dir + "/monitor_raw.csv");
    rows.push_back(RowOf(c, id, counters));
  }
  const SatelliteRow total = TotalOf(c, rows, (*scratch_)[2], (*scratch_)[3]);
  std::FILE* csv = OpenCsv(options_.out_dir + "/monitor_satellites.csv", SatellitesCsvHeader());
  for (const SatelliteRow& r : rows) WriteSatelliteCsvRow(csv, r);
  WriteSatelliteCsvRow(csv, total);
  std::fclose(csv);
  const ReaderCounters readers = misses_.Update(CountersOf(node_));
  const MonitorStatsOptions& o = c.satellite(1).options();
  nlohmann::json j;
  j["duration_s"] = duration_s;
  j["satellite_count"] = c.satellites();
  j["nominal_rate_hz"] = o.rate_hz;
  j["age_clock"] = Describe(o.age_clock);
  j["memory_bytes"] = c.MemoryBytes();
  j["memory_bytes_per_satellite"] = c.satellite(1).MemoryBytes();
  j["ring_dropped"] = readers.ring_dropped;
  nlohmann::json outside;
  nlohmann::json reader_totals;
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    const auto t = static_cast<Topic>(i);
    if (i < kStreamCount) outside[TopicLabel(t)] = c.outside(t);
    reader_totals[TopicLabel(t)] = {{"deadline_misses", readers.deadline_misses[i]},
                                    {"deadline_misses_total", readers.deadline_misses_total[i]},
                                    {"matched_writers", readers.matched[i]}};
  }
  outside[TopicLabel(Topic::kLoopTiming)] = c.timing_outside();
  outside["command_receipt"] = c.receipts_outside();
  j["outside_satellites"] = outside;
  j["readers"] = reader_totals;
  j["satellites"] = nlohmann::json::array();
  for (const SatelliteRow& r : rows) j["satellites"].push_back(ToJson(r));
  j["total"] = ToJson(total);
  std::ofstream(options_.out_dir + "/monitor_summary.json") << j.dump(2) << '\n';
  return j;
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
    DrainAll();
    const std::int64_t now = rt::NowNs();
    if (now >= next_tick_ns) {
      if (constellation_ != nullptr) {
        TickSatellites(now);
      } else {
        Tick(now);
      }
      next_tick_ns += rt::kNsPerSecond;
    }
    if (now >= end_ns) break;
    if (now > next_drain_ns + drain_ns) next_drain_ns = now;  // behind: do not burst
  }
  // Stopped: the samples still on their way (a loaded host's receive threads run behind) are
  // taken until the readers have been quiet for kStopQuietNs, at most kStopGraceNs.
  constexpr std::int64_t kStopQuietNs = 100'000'000, kStopGraceNs = 1'000'000'000;
  const std::int64_t stopped_ns = rt::NowNs();
  for (std::int64_t quiet_since_ns = stopped_ns;;) {
    const std::size_t taken = DrainAll();
    const std::int64_t now = rt::NowNs();
    if (taken > 0) quiet_since_ns = now;
    if (now - quiet_since_ns >= kStopQuietNs || now - stopped_ns >= kStopGraceNs) break;
    rt::SleepUntil(now + drain_ns);
  }
  const double duration_s = static_cast<double>(stopped_ns - start_ns_) / 1e9;
  if (constellation_ != nullptr) {
    const nlohmann::json summary = WriteSatellites(duration_s);
    spdlog::info("monitor: {:.1f} s, {} satellites, table in {}/monitor_satellites.csv",
                 duration_s, constellation_->satellites(), options_.out_dir);
    return summary;
  }
  const nlohmann::json summary = SummaryJson(stats_, misses_.Update(CountersOf(node_)), duration_s);
  std::ofstream(options_.out_dir + "/monitor_summary.json") << summary.dump(2) << '\n';
  WriteHistogramsCsv(stats_, options_.out_dir + "/monitor_histograms.csv");
  if (stats_.options().raw_limit > 0) WriteRawCsv(stats_, options_.out_dir + "/monitor_raw.csv");
  spdlog::info("monitor: {:.1f} s, summary in {}/monitor_summary.json", duration_s,
               options_.out_dir);
  return summary;
}

}  // namespace adcs::monitor
