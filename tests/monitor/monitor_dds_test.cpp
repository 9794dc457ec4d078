// The monitor against a real Fast DDS publisher with a known pattern (UDPv4 loopback), one
// DDS domain per test so that tests run in parallel do not hear each other.
#include <gtest/gtest.h>

#include <fstream>
#include <thread>

#include "adcs/dds/qos_file.h"
#include "adcs/monitor/monitor_node.h"
#include "adcs/monitor/monitor_runner.h"
#include "adcs/monitor/pattern_source.h"
#include "adcs/rt/clock.h"

namespace adcs::monitor {
namespace {

constexpr double kRate_hz = 200.0;
constexpr std::int64_t kPeriod_ns = 5'000'000;
constexpr auto kDiscovery = std::chrono::seconds(10);
// Loopback delivery plus listener scheduling on a busy 2-core VM stays well below this [ns].
constexpr std::int64_t kTransportTol_ns = 15'000'000;

class MonitorDdsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dds::LoadQosFile(ADCS_SOURCE_DIR "/deploy/qos/adcs_qos.xml");
    dds::LoadQosFile(ADCS_SOURCE_DIR "/monitor/qos/monitor_qos.xml");
  }
  static dds::ParticipantOptions On(std::uint32_t domain, const char* name) {
    dds::ParticipantOptions o;
    o.domain_id = domain;
    o.profile = "adcs_udp_loopback";
    o.name = name;
    return o;
  }
  static MonitorNodeOptions NodeOn(std::uint32_t domain) {
    MonitorNodeOptions o;
    o.participant = On(domain, "monitor");
    return o;
  }
  // Waits until the node's readers of the three sensor streams matched a writer.
  static bool Matched(const MonitorNode& node, bool with_commands) {
    const auto end = std::chrono::steady_clock::now() + kDiscovery;
    while (std::chrono::steady_clock::now() < end) {
      if (node.matched(Topic::kAttitude) > 0 && node.matched(Topic::kBodyRate) > 0 &&
          node.matched(Topic::kWheelTelemetry) > 0 &&
          (!with_commands || node.matched(Topic::kTorqueCommand) > 0)) {
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  // Publishes `steps` steps at kRate_hz, paced on absolute deadlines.
  static void Publish(PatternSource& source, int steps) {
    std::int64_t next = rt::NowNs();
    for (int i = 0; i < steps; ++i) {
      rt::SleepUntil(next);
      source.Step();
      next += kPeriod_ns;
    }
  }
  // Lets the last samples arrive, then drains the rings into stats.
  static void Settle(MonitorNode& node, MonitorStats& stats) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    Drain(node, stats, nullptr, 0);
  }
  static MonitorStatsOptions StatsAt(double rate_hz) {
    MonitorStatsOptions o;
    o.rate_hz = rate_hz;
    return o;
  }
};

TEST_F(MonitorDdsTest, EveryTenthSampleDroppedIsTenPercentLost) {
  // GIVEN the monitor and a publisher that skips every 10th seq, on domain 61
  MonitorNode node(NodeOn(61));
  MonitorStats stats(StatsAt(kRate_hz));
  dds::Participant participant(On(61, "pattern"));
  PatternOptions pattern;
  pattern.drop_every = 10;
  PatternSource source(participant, pattern);
  ASSERT_TRUE(source.WaitForReaders(1, kDiscovery));
  ASSERT_TRUE(Matched(node, false));
  // WHEN it publishes seqs 1..501 (the 50 multiples of 10 skipped)
  Publish(source, 501);
  Settle(node, stats);
  // THEN every sensor topic shows 451 received and 50 lost: 10 % of the 501 seqs sent
  for (const Topic t : {Topic::kAttitude, Topic::kBodyRate, Topic::kWheelTelemetry}) {
    const SequenceTracker& q = stats.topic(t).sequence();
    EXPECT_EQ(q.received(), 451U) << TopicLabel(t);
    EXPECT_EQ(q.lost(), 50U) << TopicLabel(t);
    EXPECT_NEAR(q.loss_fraction(), 50.0 / 501.0, 1e-12) << TopicLabel(t);
  }
  EXPECT_EQ(node.ring_dropped(), 0U);
}

TEST_F(MonitorDdsTest, BackDatedStampsShowAsThatAge) {
  // GIVEN a publisher whose stamps are 20 ms old when written, answering with commands, domain 62
  constexpr std::int64_t kDelay_ns = 20'000'000;
  MonitorNode node(NodeOn(62));
  MonitorStats stats(StatsAt(kRate_hz));
  dds::Participant participant(On(62, "pattern"));
  PatternOptions pattern;
  pattern.stamp_delay_ns = kDelay_ns;
  pattern.with_commands = true;
  PatternSource source(participant, pattern);
  ASSERT_TRUE(source.WaitForReaders(1, kDiscovery));
  ASSERT_TRUE(Matched(node, true));
  // WHEN it publishes 200 steps
  Publish(source, 200);
  Settle(node, stats);
  // THEN the attitude age is never below 20 ms and its median is 20 ms plus transport
  const LogHistogram& age = stats.topic(Topic::kAttitude).age();
  ASSERT_GT(age.count(), 150U);
  EXPECT_GE(age.min(), kDelay_ns);
  EXPECT_LE(age.Percentile(0.5), kDelay_ns + kTransportTol_ns);
  // AND the command answering a 20 ms old attitude shows sensor → command made of 20 ms
  const LogHistogram& made = stats.end_to_end().sensor_to_command_made();
  ASSERT_GT(made.count(), 150U);
  EXPECT_GE(made.min(), kDelay_ns);
  EXPECT_LE(made.Percentile(0.5), kDelay_ns + kTransportTol_ns);
}

TEST_F(MonitorDdsTest, TelemetryJoinsItsCommandAndShowsTheBusOverDds) {
  // GIVEN a publisher of attitude, commands answering it and telemetry answering each command
  // (frames "written" between command and telemetry), on a healthy bus, on domain 66
  MonitorNode node(NodeOn(66));
  MonitorStats stats(StatsAt(kRate_hz));
  dds::Participant participant(On(66, "pattern"));
  PatternOptions pattern;
  pattern.with_commands = true;
  PatternSource source(participant, pattern);
  ASSERT_TRUE(source.WaitForReaders(1, kDiscovery));
  ASSERT_TRUE(Matched(node, true));
  // WHEN it publishes 200 steps
  Publish(source, 200);
  Settle(node, stats);
  // THEN (nearly) every telemetry sample joined its command and that command's attitude: the
  // hops are recorded once per command, none negative, and the bus shows error active
  const EndToEnd& e = stats.end_to_end();
  ASSERT_GT(e.sensor_to_telemetry().count(), 150U);
  EXPECT_EQ(e.command_to_frame().count(), e.command_to_telemetry().count());
  EXPECT_GE(e.command_to_frame().min(), 0);
  EXPECT_GE(e.frame_to_telemetry().min(), 0);
  EXPECT_LE(e.sensor_to_telemetry().Percentile(0.5), kTransportTol_ns);
  EXPECT_EQ(e.telemetry_answering_nothing(), 0U);
  EXPECT_EQ(e.telemetry_answering_older(), 0U);
  EXPECT_TRUE(stats.bus().seen());
  EXPECT_STREQ(BusStateLabel(stats.bus().state()), "error_active");
}

TEST_F(MonitorDdsTest, StoppedWriterIsADeadlineMiss) {
  // GIVEN the monitor (requesting 50 ms) and a publisher at 200 Hz on domain 63
  MonitorNode node(NodeOn(63));
  MonitorStats stats(StatsAt(kRate_hz));
  dds::Participant participant(On(63, "pattern"));
  PatternSource source(participant, PatternOptions{});
  ASSERT_TRUE(source.WaitForReaders(1, kDiscovery));
  ASSERT_TRUE(Matched(node, false));
  Publish(source, 100);
  const std::uint64_t before = node.deadline_misses(Topic::kAttitude);
  // WHEN the writer stays alive but stops writing for 600 ms (12 deadline periods)
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  // THEN the monitor's reader reported deadline misses (at least half of the 12 periods)
  EXPECT_GE(node.deadline_misses(Topic::kAttitude) - before, 6U);
  EXPECT_GE(node.deadline_misses(Topic::kBodyRate), 6U);
}

TEST_F(MonitorDdsTest, LoopTimingSamplesBecomeProcessTiming) {
  // GIVEN a writer of adcs/loop_timing as "controller" with known window values, domain 64
  MonitorNode node(NodeOn(64));
  MonitorStats stats(StatsAt(kRate_hz));
  dds::Participant participant(On(64, "controller"));
  dds::Writer<adcs::msg::LoopTimingPubSubType> writer(participant, idl::kLoopTimingTopic, "timing_writer");
  ASSERT_TRUE(writer.WaitForMatch(1, kDiscovery));
  // A best-effort reader drops samples of writers it has not matched yet: wait for its side too.
  const auto end = std::chrono::steady_clock::now() + kDiscovery;
  while (node.matched(Topic::kLoopTiming) == 0 && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_GT(node.matched(Topic::kLoopTiming), 0);
  // WHEN three windows are published, the second with a 70 us worst wake-up, 1 overrun
  adcs::msg::LoopTiming s;
  s.satellite_id(1);
  s.process("controller");
  s.sched_policy(1);
  s.sched_priority(80);
  for (std::uint64_t k = 1; k <= 3; ++k) {
    adcs::msg::SourceStamp stamp;
    stamp.seq(k);
    stamp.mono_ns(rt::NowNs());
    s.stamp(stamp);
    s.cycles(100 * k);
    s.overruns(k >= 2 ? 1 : 0);
    s.wake_latency_p99_ns(30'000);
    s.wake_latency_max_ns(k == 2 ? 70'000 : 40'000);
    writer.Write(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  Settle(node, stats);
  // THEN one process "controller" with 3 samples, the exact worst wake-up and the overrun
  ASSERT_EQ(stats.processes().size(), 1U);
  const ProcessTiming& p = stats.processes().at(0);
  EXPECT_EQ(p.process, "controller");
  EXPECT_EQ(p.samples, 3U);
  EXPECT_EQ(p.wake_max.max(), 70'000);
  EXPECT_EQ(p.wake_p99.max(), 30'000);
  EXPECT_EQ(p.last.overruns, 1U);
  EXPECT_EQ(p.last.cycles, 300U);
  EXPECT_EQ(p.sequence.lost(), 0U);
}

TEST_F(MonitorDdsTest, RunnerWritesSummaryAndCsvLogs) {
  // GIVEN the runner for 1.5 s on domain 65 and a publisher dropping every 5th seq
  MonitorNode node(NodeOn(65));
  const std::string out = ::testing::TempDir() + "/adcs_monitor_runner_test";
  RunnerOptions runner_options;
  runner_options.out_dir = out;
  runner_options.duration_s = 1.5;
  runner_options.screen = ScreenMode::kQuiet;
  MonitorStatsOptions stats_options = StatsAt(kRate_hz);
  stats_options.raw_limit = 10;
  MonitorRunner runner(node, stats_options, runner_options);
  dds::Participant participant(On(65, "pattern"));
  PatternOptions pattern;
  pattern.drop_every = 5;
  PatternSource source(participant, pattern);
  ASSERT_TRUE(source.WaitForReaders(1, kDiscovery));
  ASSERT_TRUE(Matched(node, false));
  std::atomic<bool> stop{false};
  std::thread publisher([&] { Publish(source, 200); });
  // WHEN it runs to its duration
  const nlohmann::json summary = runner.Run(stop);
  publisher.join();
  // THEN the summary counts the pattern's gaps, and the files exist with their headers
  const auto lost = summary["topics"]["attitude"]["lost"].get<std::uint64_t>();
  const auto received = summary["topics"]["attitude"]["received"].get<std::uint64_t>();
  EXPECT_GT(received, 100U);
  EXPECT_NEAR(static_cast<double>(lost) / static_cast<double>(lost + received), 0.2, 0.02);
  for (const char* file : {"/monitor_summary.json", "/monitor_topics.csv", "/monitor_histograms.csv",
                           "/monitor_raw.csv", "/monitor_loop_timing.csv"}) {
    std::ifstream in(out + file);
    std::string header;
    EXPECT_TRUE(std::getline(in, header) && !header.empty()) << file;
  }
}

TEST(MatchedDeadlineMissesTest, MissesAfterTheWriterLeftAreNotCounted) {
  // GIVEN ticks: 2 misses with a writer matched, then 5 more while it is gone, then 1 back
  MatchedDeadlineMisses misses;
  ReaderCounters raw;
  const auto tick = [&](std::uint64_t total, int matched) {
    raw.deadline_misses_total[0] = total;
    raw.matched[0] = matched;
    return misses.Update(raw).deadline_misses[0];
  };
  EXPECT_EQ(tick(0, 1), 0U);
  EXPECT_EQ(tick(2, 1), 2U);
  // WHEN the writer left THEN its absence adds nothing
  EXPECT_EQ(tick(7, 0), 2U);
  // AND misses with a writer matched again count again
  EXPECT_EQ(tick(8, 1), 3U);
}

}  // namespace
}  // namespace adcs::monitor
