// Satellites 1..N in one monitor: events land in their own satellite's statistics, the totals
// are the sums, ids outside 1..N are counted and reach no satellite, with no allocation.
#include "adcs/monitor/constellation_stats.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "allocation_counter.h"

namespace adcs::monitor {
namespace {

constexpr std::int64_t kPeriod_ns = 10'000'000;  // 100 Hz

SampleEvent Sample(std::uint32_t satellite, std::uint64_t seq) {
  SampleEvent e;
  e.satellite_id = satellite;
  e.seq = seq;
  e.writer_id = 100 + satellite;  // one writer per satellite
  e.src_mono_ns = static_cast<std::int64_t>(seq) * kPeriod_ns;
  e.rx_mono_ns = e.src_mono_ns + 1000;
  return e;
}

ReaderCounters NoReaderCounters() { return ReaderCounters{}; }

TEST(ConstellationStatsTest, EachSatelliteInItsOwnRowTotalsAreTheSums) {
  // GIVEN the statistics of satellites 1..3
  MonitorStatsOptions options;
  options.rate_hz = 100.0;
  ConstellationStats stats(options, 3);
  ASSERT_EQ(stats.satellites(), 3U);
  // WHEN satellite 1 sends attitude seqs 1..10, satellite 2 seqs 1..8 without 4 and 5,
  // satellite 3 torque commands 3..6 (two sent before the monitor saw it), safe mode from 5 on,
  // and samples of satellites 0, 4 and 99 arrive on three topics (no allocation meanwhile)
  const adcs::test_support::AllocationCounter allocations;
  for (std::uint64_t k = 1; k <= 10; ++k) stats.Observe(Topic::kAttitude, Sample(1, k));
  for (std::uint64_t k = 1; k <= 8; ++k) {
    if (k != 4 && k != 5) stats.Observe(Topic::kAttitude, Sample(2, k));
  }
  for (std::uint64_t k = 3; k <= 6; ++k) {
    SampleEvent c = Sample(3, k);
    c.safe_mode = k >= 5;
    stats.Observe(Topic::kTorqueCommand, c);
  }
  stats.Observe(Topic::kAttitude, Sample(0, 1));
  stats.Observe(Topic::kAttitude, Sample(4, 11));
  stats.Observe(Topic::kTorqueCommand, Sample(99, 2));
  stats.Observe(Topic::kBodyRate, Sample(4, 1));
  LoopTimingEvent timing;
  timing.sample = Sample(7, 1);
  stats.Observe(timing);
  ReceiptEvent receipt;
  receipt.satellite_id = 65;
  stats.Observe(receipt);
  EXPECT_EQ(allocations.count(), 0);
  // THEN each satellite's statistics hold its own samples only
  EXPECT_EQ(stats.satellite(1).topic(Topic::kAttitude).sequence().received(), 10U);
  EXPECT_EQ(stats.satellite(1).topic(Topic::kAttitude).sequence().lost(), 0U);
  EXPECT_EQ(stats.satellite(2).topic(Topic::kAttitude).sequence().received(), 6U);
  EXPECT_EQ(stats.satellite(2).topic(Topic::kAttitude).sequence().lost(), 2U);
  EXPECT_EQ(stats.satellite(3).topic(Topic::kAttitude).sequence().received(), 0U);
  EXPECT_EQ(stats.satellite(3).topic(Topic::kTorqueCommand).sequence().received(), 4U);
  EXPECT_EQ(stats.satellite(3).topic(Topic::kTorqueCommand).sequence().before_first(), 2U);
  EXPECT_EQ(stats.satellite(3).end_to_end().safe_mode_commands(), 2U);
  for (std::uint32_t id = 1; id <= 3; ++id) {
    EXPECT_EQ(stats.satellite(id).topic(Topic::kAttitude).wrong_satellite(), 0U) << id;
    EXPECT_EQ(stats.satellite(id).topic(Topic::kBodyRate).sequence().received(), 0U) << id;
    EXPECT_EQ(stats.satellite(id).processes().size(), 0U) << id;
  }
  // and the ids outside 1..3 are counted per topic;
  EXPECT_EQ(stats.outside(Topic::kAttitude), 2U);
  EXPECT_EQ(stats.outside(Topic::kBodyRate), 1U);
  EXPECT_EQ(stats.outside(Topic::kTorqueCommand), 1U);
  EXPECT_EQ(stats.outside(Topic::kWheelTelemetry), 0U);
  EXPECT_EQ(stats.timing_outside(), 1U);
  EXPECT_EQ(stats.receipts_outside(), 1U);
  // the rows carry the same counts, with the reader's per-satellite deadline misses
  std::vector<SatelliteRow> rows;
  for (std::uint32_t id = 1; id <= 3; ++id) {
    ReaderCounters readers = NoReaderCounters();
    readers.deadline_misses[Index(Topic::kAttitude)] = id == 2 ? 7 : 0;
    rows.push_back(RowOf(stats, id, readers));
  }
  EXPECT_EQ(rows[1].satellite, "2");
  EXPECT_EQ(rows[1].streams[Index(Topic::kAttitude)].received, 6U);
  EXPECT_EQ(rows[1].streams[Index(Topic::kAttitude)].lost, 2U);
  EXPECT_EQ(rows[1].streams[Index(Topic::kAttitude)].deadline_misses, 7U);
  EXPECT_EQ(rows[2].safe_mode_commands, 2U);
  // and the total row is their sum, with the 4 stream samples outside 1..3 as wrong_satellite.
  LogHistogram round_trip, sensor_to_command;
  const SatelliteRow total = TotalOf(stats, rows, round_trip, sensor_to_command);
  EXPECT_EQ(total.satellite, "total");
  for (std::size_t i = 0; i < kStreamCount; ++i) {
    std::uint64_t received = 0, lost = 0, before_first = 0, misses = 0;
    for (const SatelliteRow& r : rows) {
      received += r.streams[i].received;
      lost += r.streams[i].lost;
      before_first += r.streams[i].before_first;
      misses += r.streams[i].deadline_misses;
    }
    EXPECT_EQ(total.streams[i].received, received) << i;
    EXPECT_EQ(total.streams[i].lost, lost) << i;
    EXPECT_EQ(total.streams[i].before_first, before_first) << i;
    EXPECT_EQ(total.streams[i].deadline_misses, misses) << i;
  }
  EXPECT_EQ(total.streams[Index(Topic::kAttitude)].received, 16U);
  EXPECT_EQ(total.wrong_satellite, 4U);
  EXPECT_EQ(total.safe_mode_commands, 2U);
  // The CSV row has one field per header column.
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  WriteSatelliteCsvRow(f, total);
  std::rewind(f);
  char line[1024] = {};
  ASSERT_NE(std::fgets(line, sizeof line, f), nullptr);
  std::fclose(f);
  const auto fields = [](const std::string& s) { return std::count(s.begin(), s.end(), ',') + 1; };
  EXPECT_EQ(fields(line), fields(SatellitesCsvHeader()));
  EXPECT_EQ(std::string(line).rfind("total,16,", 0), 0U) << line;
}

TEST(ConstellationStatsTest, MemoryIsFixedPerSatelliteAndBounded) {
  // GIVEN 64 satellites (the most): memory is each satellite's fixed statistics
  MonitorStatsOptions options;
  ConstellationStats stats(options, ConstellationStats::kMaxSatellites);
  const std::size_t per_satellite = stats.satellite(1).MemoryBytes();
  EXPECT_EQ(stats.MemoryBytes(), sizeof(ConstellationStats) + 64 * per_satellite);
  // under 2 MiB a satellite (1.45 MiB at this commit; monitor/README.md gives the figure)
  EXPECT_LT(per_satellite, std::size_t{2} << 20);
  std::printf("per satellite: %zu bytes; 64 satellites: %zu bytes\n", per_satellite,
              stats.MemoryBytes());
  // WHEN 100 000 samples arrive, THEN it does not change
  for (std::uint64_t k = 1; k <= 100000; ++k) {
    stats.Observe(Topic::kAttitude, Sample(static_cast<std::uint32_t>(k % 64) + 1, k / 64 + 1));
  }
  EXPECT_EQ(stats.MemoryBytes(), sizeof(ConstellationStats) + 64 * per_satellite);
}

TEST(ConstellationStatsTest, SatelliteCountOutsideOneTo64IsRefused) {
  MonitorStatsOptions options;
  EXPECT_THROW(ConstellationStats(options, 0), std::invalid_argument);
  EXPECT_THROW(ConstellationStats(options, 65), std::invalid_argument);
}

}  // namespace
}  // namespace adcs::monitor
