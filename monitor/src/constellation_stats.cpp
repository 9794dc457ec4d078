#include "adcs/monitor/constellation_stats.h"

#include <stdexcept>

namespace adcs::monitor {

ConstellationStats::ConstellationStats(const MonitorStatsOptions& options,
                                       std::uint32_t satellites) {
  if (satellites < 1 || satellites > kMaxSatellites) {
    throw std::invalid_argument("satellites: " + std::to_string(satellites) +
                                " is outside 1.." + std::to_string(kMaxSatellites));
  }
  stats_.reserve(satellites);
  for (std::uint32_t id = 1; id <= satellites; ++id) {
    MonitorStatsOptions own = options;
    own.satellite_id = id;
    stats_.emplace_back(own);
  }
}

void ConstellationStats::Observe(Topic topic, const SampleEvent& event) noexcept {
  if (Index(topic) >= kStreamCount) return;
  if (!Inside(event.satellite_id)) {
    ++outside_[Index(topic)];
    return;
  }
  stats_[event.satellite_id - 1].Observe(topic, event);
}

void ConstellationStats::Observe(const LoopTimingEvent& event) noexcept {
  if (!Inside(event.sample.satellite_id)) {
    ++timing_outside_;
    return;
  }
  stats_[event.sample.satellite_id - 1].Observe(event);
}

void ConstellationStats::Observe(const ReceiptEvent& event) noexcept {
  if (!Inside(event.satellite_id)) {
    ++receipts_outside_;
    return;
  }
  stats_[event.satellite_id - 1].Observe(event);
}

std::size_t ConstellationStats::MemoryBytes() const noexcept {
  std::size_t bytes = sizeof(ConstellationStats);
  for (const MonitorStats& s : stats_) bytes += s.MemoryBytes();
  return bytes;
}

SatelliteRow RowOf(const ConstellationStats& stats, std::uint32_t id,
                   const ReaderCounters& readers) {
  const MonitorStats& s = stats.satellite(id);
  SatelliteRow row;
  row.satellite = std::to_string(id);
  for (std::size_t i = 0; i < kStreamCount; ++i) {
    const SequenceTracker q = s.topic(static_cast<Topic>(i)).sequence();
    row.streams[i] = {q.received(), q.lost(), q.before_first(), readers.deadline_misses[i]};
    row.wrong_satellite += s.topic(static_cast<Topic>(i)).wrong_satellite();  // 0: routed
  }
  row.safe_mode_commands = s.end_to_end().safe_mode_commands();
  row.unanswered_commands = s.end_to_end().unanswered_commands();
  for (std::size_t i = 0; i < s.processes().size(); ++i) {
    row.loop_overruns += s.processes().at(i).last.overruns;
    row.loop_deadline_misses += s.processes().at(i).last.deadline_misses;
  }
  row.receipts = s.loop_clocks().receipts();
  row.round_trip = &s.loop_clocks().round_trip();
  // Controller's stamp − plant's: withheld where their clocks do not compare (as in the JSON).
  if (s.Comparable("plant_sim", "controller", false)) {
    row.sensor_to_command = &s.end_to_end().sensor_to_command_made();
  }
  return row;
}

SatelliteRow TotalOf(const ConstellationStats& stats, const std::vector<SatelliteRow>& rows,
                     LogHistogram& round_trip, LogHistogram& sensor_to_command) {
  SatelliteRow total;
  total.satellite = "total";
  round_trip.Reset();
  sensor_to_command.Reset();
  for (const SatelliteRow& r : rows) {
    for (std::size_t i = 0; i < kStreamCount; ++i) {
      total.streams[i].received += r.streams[i].received;
      total.streams[i].lost += r.streams[i].lost;
      total.streams[i].before_first += r.streams[i].before_first;
      total.streams[i].deadline_misses += r.streams[i].deadline_misses;
    }
    total.wrong_satellite += r.wrong_satellite;
    total.safe_mode_commands += r.safe_mode_commands;
    total.unanswered_commands += r.unanswered_commands;
    total.loop_overruns += r.loop_overruns;
    total.loop_deadline_misses += r.loop_deadline_misses;
    total.receipts += r.receipts;
    if (r.round_trip != nullptr) round_trip.Merge(*r.round_trip);
    if (r.sensor_to_command != nullptr) sensor_to_command.Merge(*r.sensor_to_command);
  }
  for (std::size_t i = 0; i < kStreamCount; ++i) {
    total.wrong_satellite += stats.outside(static_cast<Topic>(i));
  }
  total.round_trip = &round_trip;
  total.sensor_to_command = &sensor_to_command;
  return total;
}

namespace {
constexpr std::array<Topic, kStreamCount> kStreams{Topic::kAttitude, Topic::kBodyRate,
                                                   Topic::kTorqueCommand, Topic::kWheelTelemetry};

// A percentile column: empty when the histogram holds nothing.
std::string PercentileField(const LogHistogram* h, double q) {
  if (h == nullptr || h->count() == 0) return "";
  return std::to_string(h->Percentile(q));
}
nlohmann::json PercentileJson(const LogHistogram* h, double q) {
  if (h == nullptr || h->count() == 0) return nullptr;
  return h->Percentile(q);
}
}  // namespace

const char* SatellitesCsvHeader() {
  return "satellite,"
         "attitude_received,attitude_lost,attitude_before_first,attitude_deadline_misses,"
         "body_rate_received,body_rate_lost,body_rate_before_first,body_rate_deadline_misses,"
         "torque_cmd_received,torque_cmd_lost,torque_cmd_before_first,torque_cmd_deadline_misses,"
         "wheel_tlm_received,wheel_tlm_lost,wheel_tlm_before_first,wheel_tlm_deadline_misses,"
         "wrong_satellite,safe_mode_commands,unanswered_commands,loop_overruns,"
         "loop_deadline_misses,receipts,round_trip_p50_ns,round_trip_p99_ns,"
         "sensor_to_command_p50_ns,sensor_to_command_p99_ns";
}

void WriteSatelliteCsvRow(std::FILE* f, const SatelliteRow& row) {
  std::fprintf(f, "%s", row.satellite.c_str());
  for (const Topic t : kStreams) {
    const SatelliteRow::Stream& s = row.streams[Index(t)];
    std::fprintf(f, ",%llu,%llu,%llu,%llu", static_cast<unsigned long long>(s.received),
                 static_cast<unsigned long long>(s.lost),
                 static_cast<unsigned long long>(s.before_first),
                 static_cast<unsigned long long>(s.deadline_misses));
  }
  std::fprintf(f, ",%llu,%llu,%llu,%llu,%llu,%llu,%s,%s,%s,%s\n",
               static_cast<unsigned long long>(row.wrong_satellite),
               static_cast<unsigned long long>(row.safe_mode_commands),
               static_cast<unsigned long long>(row.unanswered_commands),
               static_cast<unsigned long long>(row.loop_overruns),
               static_cast<unsigned long long>(row.loop_deadline_misses),
               static_cast<unsigned long long>(row.receipts),
               PercentileField(row.round_trip, 0.5).c_str(),
               PercentileField(row.round_trip, 0.99).c_str(),
               PercentileField(row.sensor_to_command, 0.5).c_str(),
               PercentileField(row.sensor_to_command, 0.99).c_str());
}

nlohmann::json ToJson(const SatelliteRow& row) {
  nlohmann::json j;
  j["satellite"] = row.satellite;
  for (const Topic t : kStreams) {
    const SatelliteRow::Stream& s = row.streams[Index(t)];
    const std::string p = TopicLabel(t);
    j[p + "_received"] = s.received;
    j[p + "_lost"] = s.lost;
    j[p + "_before_first"] = s.before_first;
    j[p + "_deadline_misses"] = s.deadline_misses;
  }
  j["wrong_satellite"] = row.wrong_satellite;
  j["safe_mode_commands"] = row.safe_mode_commands;
  j["unanswered_commands"] = row.unanswered_commands;
  j["loop_overruns"] = row.loop_overruns;
  j["loop_deadline_misses"] = row.loop_deadline_misses;
  j["receipts"] = row.receipts;
  j["round_trip_p50_ns"] = PercentileJson(row.round_trip, 0.5);
  j["round_trip_p99_ns"] = PercentileJson(row.round_trip, 0.99);
  j["sensor_to_command_p50_ns"] = PercentileJson(row.sensor_to_command, 0.5);
  j["sensor_to_command_p99_ns"] = PercentileJson(row.sensor_to_command, 0.99);
  return j;
}

}  // namespace adcs::monitor
