#include "adcs/monitor/monitor_stats.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <random>

#include "adcs/monitor/report_json.h"
#include "allocation_counter.h"

namespace adcs::monitor {
namespace {

constexpr std::int64_t kPeriod_ns = 1'000'000;  // 1 kHz stream
constexpr double kRateTol_hz = 1e-6;

SampleEvent Sample(std::uint64_t seq, std::int64_t src_ns, std::int64_t rx_ns) {
  SampleEvent e;
  e.seq = seq;
  e.src_mono_ns = src_ns;
  e.rx_mono_ns = rx_ns;
  e.satellite_id = 1;
  return e;
}

// Resident set size of this process [bytes] (/proc/self/statm, second field).
long ResidentBytes() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return resident * sysconf(_SC_PAGESIZE);
}

TEST(MonitorStatsTest, MemoryConstantOverTenMillionSamples) {
  // GIVEN the monitor's statistics with a raw limit of 1000 rows per topic
  MonitorStatsOptions options;
  options.rate_hz = 1000.0;
  options.raw_limit = 1000;
  MonitorStats stats(options);
  const std::size_t bytes_before = stats.MemoryBytes();
  const long rss_before = ResidentBytes();
  std::mt19937_64 rng(7);
  std::exponential_distribution<double> extra_ns(1.0 / 50e3);
  // WHEN 10^7 samples (≈ 2.8 h at 1 kHz) go through it, with a gap every 1000 and a tail
  const adcs::test_support::AllocationCounter allocations;
  std::uint64_t seq = 0;
  for (std::int64_t k = 0; k < 10'000'000; ++k) {
    seq += (k % 1000 == 999) ? 2 : 1;
    const std::int64_t src = k * kPeriod_ns;
    stats.Observe(Topic::kAttitude, Sample(seq, src, src + 80'000 + static_cast<std::int64_t>(extra_ns(rng))));
  }
  // THEN no allocation happened, the counted memory is unchanged, and RSS did not grow by 1 MiB
  EXPECT_EQ(allocations.count(), 0);
  EXPECT_EQ(stats.MemoryBytes(), bytes_before);
  EXPECT_LT(ResidentBytes() - rss_before, 1L << 20);
  // AND the counts are exact
  const TopicStats& t = stats.topic(Topic::kAttitude);
  EXPECT_EQ(t.sequence().received(), 10'000'000U);
  EXPECT_EQ(t.sequence().lost(), 10'000U);  // one seq skipped at k = 999, 1999, ...; 10^4 times
  EXPECT_EQ(t.age().count(), 10'000'000U);
  EXPECT_EQ(t.raw().size(), 1000U);
}

TEST(MonitorStatsTest, RateJitterAndAgeOfAKnownStream) {
  // GIVEN 1001 samples of a 1 kHz stream received 100 us after its stamp, every 4th sample 300 us late
  MonitorStatsOptions options;
  options.rate_hz = 1000.0;
  MonitorStats stats(options);
  for (std::int64_t k = 0; k <= 1000; ++k) {
    const std::int64_t src = k * kPeriod_ns;
    const std::int64_t late = (k % 4 == 3) ? 300'000 : 0;
    stats.Observe(Topic::kBodyRate, Sample(static_cast<std::uint64_t>(k + 1), src, src + 100'000 + late));
  }
  const TopicStats& t = stats.topic(Topic::kBodyRate);
  // THEN the age's median is 100 us and its max 400 us, exactly (both in exact buckets' bounds)
  EXPECT_LE(t.age().Percentile(0.5) - 100'000, static_cast<std::int64_t>(100'000 * LogHistogram::kRelativeError));
  EXPECT_GE(t.age().Percentile(0.5), 100'000);
  EXPECT_EQ(t.age().max(), 400'000);
  // AND the jitter is 0 for half of the intervals and 300 us for the others
  EXPECT_EQ(t.jitter().min(), 0);
  EXPECT_EQ(t.jitter().max(), 300'000);
  // AND the rate is 1000 intervals over the 1 s first-to-last span (sample 1000 is on time)
  EXPECT_NEAR(t.rate_hz(), 1000.0, kRateTol_hz);
}

TEST(MonitorStatsTest, SequencesAreTrackedPerWriter) {
  // GIVEN two writers on one topic, interleaved, each counting 1..100, the second losing seq 50
  MonitorStats stats(MonitorStatsOptions{});
  for (std::uint64_t seq = 1; seq <= 100; ++seq) {
    SampleEvent a = Sample(seq, 0, 10);
    a.writer_id = 11;
    stats.Observe(Topic::kWheelTelemetry, a);
    if (seq == 50) continue;
    SampleEvent b = Sample(seq, 0, 10);
    b.writer_id = 22;
    stats.Observe(Topic::kWheelTelemetry, b);
  }
  // THEN neither is taken for the other's repeats: 199 received, exactly 1 lost, 2 writers
  const SequenceTracker q = stats.topic(Topic::kWheelTelemetry).sequence();
  EXPECT_EQ(q.received(), 199U);
  EXPECT_EQ(q.lost(), 1U);
  EXPECT_EQ(q.duplicates_or_old(), 0U);
  EXPECT_EQ(stats.topic(Topic::kWheelTelemetry).writers(), 2U);
}

TEST(MonitorStatsTest, OtherSatelliteIsCountedNotObserved) {
  // GIVEN a sample of satellite 2 while watching satellite 1
  MonitorStats stats(MonitorStatsOptions{});
  SampleEvent e = Sample(1, 0, 10);
  e.satellite_id = 2;
  stats.Observe(Topic::kAttitude, e);
  // THEN it is counted as wrong satellite and not received
  EXPECT_EQ(stats.topic(Topic::kAttitude).wrong_satellite(), 1U);
  EXPECT_EQ(stats.topic(Topic::kAttitude).sequence().received(), 0U);
}

TEST(MonitorStatsTest, EndToEndHopsFromTheStampsCarried) {
  // GIVEN attitude k stamped at k ms, a command answering it made 300 us later and seen 400 us
  // later, its CAN frames written 500 us after the command was made, and telemetry answering
  // that command 2 ms after the command was made
  MonitorStats stats(MonitorStatsOptions{});
  for (std::uint64_t k = 1; k <= 100; ++k) {
    const auto t = static_cast<std::int64_t>(k) * 10 * kPeriod_ns;
    stats.Observe(Topic::kAttitude, Sample(k, t, t + 50'000));
    SampleEvent cmd = Sample(k, t + 300'000, t + 400'000);
    cmd.answers_seq = k;
    cmd.answers_mono_ns = t;
    stats.Observe(Topic::kTorqueCommand, cmd);
    SampleEvent tlm = Sample(k, t + 2'300'000, t + 2'350'000);
    tlm.answers_seq = k;
    tlm.answers_mono_ns = t + 300'000;
    tlm.command_frame_tx_mono_ns = t + 800'000;
    tlm.bus_state = static_cast<std::uint32_t>(BusStateCode::kErrorActive);
    stats.Observe(Topic::kWheelTelemetry, tlm);
  }
  const EndToEnd& e = stats.end_to_end();
  // THEN each hop's median is its known value (within the histogram's bound), one per command
  const auto within = [](std::int64_t got, std::int64_t want) {
    return got >= want && static_cast<double>(got) <= static_cast<double>(want) * (1.0 + LogHistogram::kRelativeError);
  };
  EXPECT_TRUE(within(e.sensor_to_command_made().Percentile(0.5), 300'000));
  EXPECT_TRUE(within(e.sensor_to_command_seen().Percentile(0.5), 400'000));
  EXPECT_TRUE(within(e.command_to_frame().Percentile(0.5), 500'000));
  EXPECT_TRUE(within(e.frame_to_telemetry().Percentile(0.5), 1'500'000));
  EXPECT_TRUE(within(e.command_to_telemetry().Percentile(0.5), 2'000'000));
  EXPECT_TRUE(within(e.sensor_to_telemetry().Percentile(0.5), 2'300'000));
  EXPECT_EQ(e.answer_lag_samples().max(), 0);
  EXPECT_EQ(e.command_to_telemetry().count(), 100U);
  EXPECT_EQ(e.sensor_to_telemetry().count(), 100U);
  EXPECT_EQ(e.unanswered_commands(), 0U);
  EXPECT_EQ(e.commands_overtaken(), 0U);
  // AND the JSON summary carries the hops and the bus state
  const nlohmann::json j = SummaryJson(stats, ReaderCounters{}, 1.0);
  EXPECT_EQ(j["end_to_end"]["command_to_frame"]["count"], 100);
  EXPECT_EQ(j["end_to_end"]["frame_to_telemetry"]["count"], 100);
  EXPECT_EQ(j["wheel_bus"]["state"], "error_active");
  EXPECT_EQ(j["wheel_bus"]["samples_in_state"]["error_active"], 100);
}

TEST(MonitorStatsTest, SummaryJsonCarriesCountsAndTheErrorBound) {
  // GIVEN a stream with one gap WHEN summarised THEN the JSON says so, with the error bound
  MonitorStats stats(MonitorStatsOptions{});
  for (const std::uint64_t seq : {1, 2, 4}) stats.Observe(Topic::kAttitude, Sample(seq, 0, 1000));
  ReaderCounters readers;
  readers.deadline_misses[0] = 3;
  const nlohmann::json j = SummaryJson(stats, readers, 1.0);
  EXPECT_EQ(j["topics"]["attitude"]["lost"], 1);
  EXPECT_EQ(j["topics"]["attitude"]["received"], 3);
  EXPECT_EQ(j["topics"]["attitude"]["deadline_misses"], 3);
  EXPECT_DOUBLE_EQ(j["histogram"]["percentile_error_bound_fraction"].get<double>(), 1.0 / 64.0);
}

}  // namespace
}  // namespace adcs::monitor
