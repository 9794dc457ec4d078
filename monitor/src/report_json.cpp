#include "adcs/monitor/report_json.h"

#include <stdexcept>
#include <vector>

namespace adcs::monitor {
namespace {

constexpr std::array<Topic, kStreamCount> kStreams{Topic::kAttitude, Topic::kBodyRate,
                                                   Topic::kTorqueCommand, Topic::kWheelTelemetry};

void AppendHistogram(std::FILE* f, const std::string& metric, const LogHistogram& h) {
  for (std::size_t i = 0; i < LogHistogram::kBucketCount; ++i) {
    if (h.bucket_count(i) == 0) continue;
    std::fprintf(f, "%s,%lld,%lld,%llu\n", metric.c_str(),
                 static_cast<long long>(LogHistogram::BucketLower(i)),
                 static_cast<long long>(LogHistogram::BucketUpper(i)),
                 static_cast<unsigned long long>(h.bucket_count(i)));
  }
  if (h.overflow() > 0) {
    std::fprintf(f, "%s,%lld,-1,%llu\n", metric.c_str(),
                 static_cast<long long>(LogHistogram::kMaxTrackedNs + 1),
                 static_cast<unsigned long long>(h.overflow()));
  }
}

// The end-to-end hops (CLOCK_MONOTONIC differences): name, histogram, from and to process.
struct Hop {
  const char* name;
  const LogHistogram& histogram;
  std::string from, to;
};
std::vector<Hop> HopsOf(const MonitorStats& stats) {
  const EndToEnd& e = stats.end_to_end();
  const std::string tlm = stats.WriterOf(Topic::kWheelTelemetry);
  return {{"sensor_to_command_made", e.sensor_to_command_made(), "plant_sim", "controller"},
          {"sensor_to_command_seen", e.sensor_to_command_seen(), "plant_sim", "monitor"},
          {"command_to_frame", e.command_to_frame(), "controller", "wheel_bridge"},
          {"frame_to_telemetry", e.frame_to_telemetry(), "wheel_bridge", "wheel_bridge"},
          {"command_to_telemetry", e.command_to_telemetry(), "controller", tlm},
          {"sensor_to_telemetry", e.sensor_to_telemetry(), "plant_sim", tlm}};
}

// A one-way figure: its distribution where its two clocks compare; else only its count and
// why it is withheld.
nlohmann::json OneWay(const LogHistogram& h, bool comparable, const std::string& basis) {
  nlohmann::json j = comparable ? ToJson(Summarize(h)) : nlohmann::json{{"count", h.count()}};
  j["comparable"] = comparable;
  j["basis"] = basis;
  return j;
}

std::string Between(const MonitorStats& stats, const std::string& a, const std::string& b) {
  const ClockPlan& plan = stats.options().clocks;
  return a + " on " + plan.HostOf(a) + ", " + b + " on " + plan.HostOf(b) + ": " +
         Describe(plan.Between(a, b));
}

std::FILE* OpenOrThrow(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot open '" + path + "' for writing");
  return f;
}

}  // namespace

nlohmann::json ToJson(const Distribution& d) {
  return {{"count", d.count},   {"min", d.min_ns},   {"p50", d.p50_ns},
          {"p99", d.p99_ns},    {"p999", d.p999_ns}, {"max", d.max_ns},
          {"mean", d.mean_ns},  {"overflow", d.overflow}, {"negative", d.negative}};
}

nlohmann::json SummaryJson(const MonitorStats& stats, const ReaderCounters& readers,
                           double duration_s) {
  const auto& o = stats.options();
  nlohmann::json j;
  j["duration_s"] = duration_s;
  j["satellite_id"] = o.satellite_id;
  j["nominal_rate_hz"] = o.rate_hz;
  j["age_clock"] = Describe(o.age_clock);
  j["units"] = "ns unless the key says otherwise";
  j["histogram"] = {{"kind", "log-linear (HDR-style), 64 sub-buckets per power of two"},
                    {"percentile_error_bound_fraction", LogHistogram::kRelativeError},
                    {"max_tracked_ns", LogHistogram::kMaxTrackedNs}};
  j["memory_bytes"] = stats.MemoryBytes();
  j["ring_dropped"] = readers.ring_dropped;
  const bool realtime_age = o.age_clock == AgeClock::kRealtime;
  for (const Topic t : kStreams) {
    const TopicStats& s = stats.topic(t);
    const SequenceTracker& q = s.sequence();
    j["topics"][TopicLabel(t)] = {
        {"received", q.received()},
        {"lost", q.lost()},
        {"before_first", q.before_first()},
        {"lost_fraction", q.loss_fraction()},
        {"duplicate_or_old", q.duplicates_or_old()},
        {"writer_restarts", q.restarts()},
        {"writers_seen", s.writers()},
        {"invalid_seq", q.invalid()},
        {"wrong_satellite", s.wrong_satellite()},
        {"deadline_misses", readers.deadline_misses[Index(t)]},
        {"deadline_misses_total", readers.deadline_misses_total[Index(t)]},
        {"matched_writers", readers.matched[Index(t)]},
        {"rate_hz", s.rate_hz()},
        {"nominal_period_ns", s.nominal_period_ns()},
        {"interarrival", ToJson(Summarize(s.interarrival()))},
        {"jitter", ToJson(Summarize(s.jitter()))},
        {"age", OneWay(s.age(), stats.Comparable(stats.WriterOf(t), "monitor", realtime_age),
                       Between(stats, stats.WriterOf(t), "monitor"))}};
  }
  nlohmann::json processes = nlohmann::json::object();
  for (std::size_t i = 0; i < stats.processes().size(); ++i) {
    const ProcessTiming& p = stats.processes().at(i);
    const LoopTimingEvent& l = p.last;
    processes[p.process] = {
        {"samples", p.samples},
        {"lost_samples", p.sequence.lost()},
        {"period_ns", l.period_ns},
        {"sched_policy", l.sched_policy == 1 ? "SCHED_FIFO" : "SCHED_OTHER"},
        {"sched_priority", l.sched_priority},
        {"cycles", l.cycles},
        {"overruns", l.overruns},
        {"deadline_misses", l.deadline_misses},
        {"wake_latency", {{"median_window_p50", p.wake_p50.Percentile(0.5)},
                          {"worst_window_p99", p.wake_p99.max()},
                          {"max", p.wake_max.max()}}},
        {"exec", {{"median_window_p50", p.exec_p50.Percentile(0.5)},
                  {"worst_window_p99", p.exec_p99.max()},
                  {"max", p.exec_max.max()}}},
        {"sample_age", OneWay(p.age, stats.Comparable(p.process, "monitor", realtime_age),
                              Between(stats, p.process, "monitor"))}};
  }
  j["processes"] = processes;
  j["loop_timing_topic"] = {{"deadline_misses", readers.deadline_misses[Index(Topic::kLoopTiming)]},
                            {"deadline_misses_total", readers.deadline_misses_total[Index(Topic::kLoopTiming)]},
                            {"matched_writers", readers.matched[Index(Topic::kLoopTiming)]},
                            {"wrong_satellite", stats.timing_wrong_satellite()},
                            {"processes_ignored", stats.processes().ignored()}};
  const EndToEnd& e = stats.end_to_end();
  j["end_to_end"] = {
      {"answer_lag_samples", ToJson(Summarize(e.answer_lag_samples()))},
      {"unanswered_commands", e.unanswered_commands()},
      {"repeated_answers", e.repeated_answers()},
      {"safe_mode_commands", e.safe_mode_commands()},
      {"telemetry_answering_nothing", e.telemetry_answering_nothing()},
      {"telemetry_answering_older", e.telemetry_answering_older()},
      {"telemetry_unjoined", e.telemetry_unjoined()},
      {"commands_overtaken", e.commands_overtaken()}};
  for (const Hop& h : HopsOf(stats)) {
    j["end_to_end"][h.name] = OneWay(h.histogram, stats.Comparable(h.from, h.to, false),
                                     Between(stats, h.from, h.to));
  }
  const LoopClocks& c = stats.loop_clocks();
  const auto leg = [&c](const LogHistogram& h) {
    nlohmann::json l = OneWay(h, c.OneWayComparable(h), Describe(c.basis()));
    if (c.basis() == ClockBasis::kEstimated) l["uncertainty_ns"] = c.offset_uncertainty_ns();
    return l;
  };
  nlohmann::json hosts = nlohmann::json::object();  // as --host named them (none: one host)
  for (const auto& [process, host] : o.clocks.host_of) hosts[process] = host;
  j["clocks"] = {
      {"hosts", hosts},
      {"synchronised", o.clocks.synchronised},
      {"receipts", c.receipts()},
      {"incomplete_receipts", c.incomplete()},
      {"round_trip", ToJson(Summarize(c.round_trip()))},
      {"controller_dwell", ToJson(Summarize(c.controller_dwell()))},
      {"network", ToJson(Summarize(c.network()))},
      {"controller_offset", {{"of", "controller's CLOCK_MONOTONIC minus plant_sim's"},
                             {"offset_ns", c.offset_ns()},
                             {"uncertainty_ns", c.offset_uncertainty_ns()},
                             {"restarts", c.offset_restarts()}}},
      {"one_way", {{"plant_to_controller", leg(c.plant_to_controller())},
                   {"controller_to_plant", leg(c.controller_to_plant())}}}};
  const BusView& b = stats.bus();
  nlohmann::json samples_in = nlohmann::json::object();
  for (std::uint32_t code = 0; code < kBusStateCount; ++code) {
    samples_in[BusStateLabel(code)] = b.samples_in(static_cast<BusStateCode>(code));
  }
  j["wheel_bus"] = {{"seen", b.seen()},
                    {"state", BusStateLabel(b.state())},
                    {"error_frames", b.last().bus_error_frames},
                    {"bus_off_episodes", b.last().bus_off_episodes},
                    {"frames_dropped_on_write", b.last().frames_dropped_on_write},
                    {"frames_rejected", b.last().frames_rejected},
                    {"state_changes", b.changes()},
                    {"invalid_state_samples", b.invalid()},
                    {"samples_in_state", samples_in}};
  return j;
}

void WriteHistogramsCsv(const MonitorStats& stats, const std::string& path) {
  std::FILE* f = OpenOrThrow(path);
  std::fprintf(f, "metric,lower_ns,upper_ns,count\n");
  for (const Topic t : kStreams) {
    const std::string name = TopicLabel(t);
    AppendHistogram(f, name + ".interarrival", stats.topic(t).interarrival());
    AppendHistogram(f, name + ".jitter", stats.topic(t).jitter());
    if (stats.Comparable(stats.WriterOf(t), "monitor",
                         stats.options().age_clock == AgeClock::kRealtime)) {
      AppendHistogram(f, name + ".age", stats.topic(t).age());
    }
  }
  for (const Hop& h : HopsOf(stats)) {  // only the hops whose clocks compare
    if (stats.Comparable(h.from, h.to, false)) AppendHistogram(f, std::string("e2e.") + h.name, h.histogram);
  }
  AppendHistogram(f, "clocks.round_trip", stats.loop_clocks().round_trip());
  for (std::size_t i = 0; i < stats.processes().size(); ++i) {
    const ProcessTiming& p = stats.processes().at(i);
    AppendHistogram(f, p.process + ".wake_window_p99", p.wake_p99);
    AppendHistogram(f, p.process + ".wake_window_max", p.wake_max);
    AppendHistogram(f, p.process + ".exec_window_p99", p.exec_p99);
  }
  std::fclose(f);
}

void WriteRawCsv(const MonitorStats& stats, const std::string& path) {
  std::FILE* f = OpenOrThrow(path);
  std::fprintf(f, "topic,seq,rx_mono_ns,age_ns,interarrival_ns\n");
  for (const Topic t : kStreams) {
    for (const RawSample& r : stats.topic(t).raw()) {
      std::fprintf(f, "%s,%llu,%lld,%lld,%lld\n", TopicLabel(t),
                   static_cast<unsigned long long>(r.seq), static_cast<long long>(r.rx_mono_ns),
                   static_cast<long long>(r.age_ns), static_cast<long long>(r.interarrival_ns));
    }
  }
  std::fclose(f);
}

const char* TopicsCsvHeader() {
  return "t_s,topic,received,lost,deadline_misses,window_rate_hz,age_p50_ns,age_p99_ns,"
         "age_max_ns,jitter_p99_ns,jitter_max_ns";
}

void WriteTopicsCsvRow(std::FILE* f, double t_s, Topic t, std::uint64_t received,
                       std::uint64_t lost, std::uint64_t deadline_misses, double window_rate_hz,
                       const LogHistogram& age, const LogHistogram& jitter) {
  std::fprintf(f, "%.3f,%s,%llu,%llu,%llu,%.2f,%lld,%lld,%lld,%lld,%lld\n", t_s, TopicLabel(t),
               static_cast<unsigned long long>(received), static_cast<unsigned long long>(lost),
               static_cast<unsigned long long>(deadline_misses), window_rate_hz,
               static_cast<long long>(age.Percentile(0.5)),
               static_cast<long long>(age.Percentile(0.99)), static_cast<long long>(age.max()),
               static_cast<long long>(jitter.Percentile(0.99)),
               static_cast<long long>(jitter.max()));
}

void WriteTopicsCsvRows(std::FILE* f, double t_s, const MonitorStats& stats,
                        const ReaderCounters& readers,
                        const std::array<double, kStreamCount>& window_rates_hz) {
  for (const Topic t : kStreams) {
    const TopicStats& s = stats.topic(t);
    WriteTopicsCsvRow(f, t_s, t, s.sequence().received(), s.sequence().lost(),
                      readers.deadline_misses[Index(t)], window_rates_hz[Index(t)], s.age(),
                      s.jitter());
  }
}

const char* LoopTimingCsvHeader() {
  return "t_s,process,seq,period_ns,sched_policy,sched_priority,cycles,overruns,deadline_misses,"
         "wake_p50_ns,wake_p99_ns,wake_max_ns,exec_p50_ns,exec_p99_ns,exec_max_ns";
}

void WriteLoopTimingCsvRow(std::FILE* f, double t_s, const LoopTimingEvent& e) {
  std::fprintf(f, "%.3f,%s,%llu,%lld,%d,%d,%llu,%llu,%llu,%lld,%lld,%lld,%lld,%lld,%lld\n", t_s,
               e.process.data(), static_cast<unsigned long long>(e.sample.seq),
               static_cast<long long>(e.period_ns), e.sched_policy, e.sched_priority,
               static_cast<unsigned long long>(e.cycles),
               static_cast<unsigned long long>(e.overruns),
               static_cast<unsigned long long>(e.deadline_misses),
               static_cast<long long>(e.wake_p50_ns), static_cast<long long>(e.wake_p99_ns),
               static_cast<long long>(e.wake_max_ns), static_cast<long long>(e.exec_p50_ns),
               static_cast<long long>(e.exec_p99_ns), static_cast<long long>(e.exec_max_ns));
}

}  // namespace adcs::monitor
