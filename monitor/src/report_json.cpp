#include "adcs/monitor/report_json.h"

#include <stdexcept>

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
  for (const Topic t : kStreams) {
    const TopicStats& s = stats.topic(t);
    const SequenceTracker& q = s.sequence();
    j["topics"][TopicLabel(t)] = {
        {"received", q.received()},
        {"lost", q.lost()},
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
        {"age", ToJson(Summarize(s.age()))}};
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
        {"sample_age", ToJson(Summarize(p.age))}};
  }
  j["processes"] = processes;
  j["loop_timing_topic"] = {{"deadline_misses", readers.deadline_misses[Index(Topic::kLoopTiming)]},
                            {"deadline_misses_total", readers.deadline_misses_total[Index(Topic::kLoopTiming)]},
                            {"matched_writers", readers.matched[Index(Topic::kLoopTiming)]},
                            {"wrong_satellite", stats.timing_wrong_satellite()},
                            {"processes_ignored", stats.processes().ignored()}};
  const EndToEnd& e = stats.end_to_end();
  j["end_to_end"] = {
      {"sensor_to_command_made", ToJson(Summarize(e.sensor_to_command_made()))},
      {"sensor_to_command_seen", ToJson(Summarize(e.sensor_to_command_seen()))},
      {"command_to_frame", ToJson(Summarize(e.command_to_frame()))},
      {"frame_to_telemetry", ToJson(Summarize(e.frame_to_telemetry()))},
      {"command_to_telemetry", ToJson(Summarize(e.command_to_telemetry()))},
      {"sensor_to_telemetry", ToJson(Summarize(e.sensor_to_telemetry()))},
      {"answer_lag_samples", ToJson(Summarize(e.answer_lag_samples()))},
      {"unanswered_commands", e.unanswered_commands()},
      {"repeated_answers", e.repeated_answers()},
      {"safe_mode_commands", e.safe_mode_commands()},
      {"telemetry_answering_nothing", e.telemetry_answering_nothing()},
      {"telemetry_answering_older", e.telemetry_answering_older()},
      {"telemetry_unjoined", e.telemetry_unjoined()},
      {"commands_overtaken", e.commands_overtaken()}};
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
    AppendHistogram(f, name + ".age", stats.topic(t).age());
  }
  const EndToEnd& e = stats.end_to_end();
  AppendHistogram(f, "e2e.sensor_to_command_made", e.sensor_to_command_made());
  AppendHistogram(f, "e2e.sensor_to_command_seen", e.sensor_to_command_seen());
  AppendHistogram(f, "e2e.command_to_frame", e.command_to_frame());
  AppendHistogram(f, "e2e.frame_to_telemetry", e.frame_to_telemetry());
  AppendHistogram(f, "e2e.command_to_telemetry", e.command_to_telemetry());
  AppendHistogram(f, "e2e.sensor_to_telemetry", e.sensor_to_telemetry());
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

void WriteTopicsCsvRows(std::FILE* f, double t_s, const MonitorStats& stats,
                        const ReaderCounters& readers,
                        const std::array<double, kStreamCount>& window_rates_hz) {
  for (const Topic t : kStreams) {
    const TopicStats& s = stats.topic(t);
    std::fprintf(f, "%.3f,%s,%llu,%llu,%llu,%.2f,%lld,%lld,%lld,%lld,%lld\n", t_s, TopicLabel(t),
                 static_cast<unsigned long long>(s.sequence().received()),
                 static_cast<unsigned long long>(s.sequence().lost()),
                 static_cast<unsigned long long>(readers.deadline_misses[Index(t)]),
                 window_rates_hz[Index(t)], static_cast<long long>(s.age().Percentile(0.5)),
                 static_cast<long long>(s.age().Percentile(0.99)),
                 static_cast<long long>(s.age().max()),
                 static_cast<long long>(s.jitter().Percentile(0.99)),
                 static_cast<long long>(s.jitter().max()));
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
