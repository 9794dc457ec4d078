// The monitor against a real Fast DDS publisher with a known pattern (UDPv4 loopback), one
// DDS domain per test so that tests run in parallel do not hear each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <thread>
#include <vector>

#include "adcs/dds/qos_file.h"
#include "adcs/idl/topics.h"
#include "adcs/monitor/monitor_node.h"
#include "adcs/monitor/monitor_runner.h"
#include "adcs/monitor/pattern_source.h"
#include "adcs/rt/clock.h"

namespace adcs::monitor {
namespace {

constexpr double kRate_hz = 200.0;
constexpr std::int64_t kPeriod_ns = 5'000'000;
constexpr auto kDiscovery = std::chrono::seconds(10);
// Best effort on loopback loses a sample only when a receive socket buffer overflows, i.e. when
// the monitor's receive thread is starved for far longer than a host stall (10-15 ms, 2 or 3
// samples of a topic at 200 Hz): at least this share of the samples written must arrive.
constexpr double kMinReceivedShare = 0.8;

// When the source's Step() for one seq began and ended (CLOCK_MONOTONIC [ns]): its stamps were
// taken in between.
struct StepWindow {
  std::int64_t begin_ns{0};
  std::int64_t end_ns{0};
};

class MonitorDdsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dds::LoadQosFile(ADCS_SOURCE_DIR "/deploy/qos/adcs_qos.xml");
    dds::LoadQosFile(ADCS_SOURCE_DIR "/monitor/qos/monitor_qos.xml");
  }
  static dds::ParticipantOptions On(std::uint32_t domain, const char* name) {
    dds::ParticipantOptions o;
    o.domain_id = domain;
    o.profile = adcs::idl::qos::kUdpLoopback;
    o.name = name;
    return o;
  }
  static MonitorNodeOptions NodeOn(std::uint32_t domain) {
    MonitorNodeOptions o;
    o.participant = On(domain, "monitor");
    o.participant.partition = dds::EverySatellitePartition();  // the monitor's own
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
  // Publishes `steps` steps at kRate_hz, paced on absolute deadlines; returns the window of
  // each step, by seq (index 0 = seq 1).
  static std::vector<StepWindow> Publish(PatternSource& source, int steps) {
    std::vector<StepWindow> windows;
    windows.reserve(static_cast<std::size_t>(steps));
    std::int64_t next = rt::NowNs();
    for (int i = 0; i < steps; ++i) {
      rt::SleepUntil(next);
      StepWindow w;
      w.begin_ns = rt::NowNs();
      source.Step();
      w.end_ns = rt::NowNs();
      windows.push_back(w);
      next += kPeriod_ns;
    }
    return windows;
  }
  // The longest step [ns]: an upper bound on any difference of two stamps of one step.
  static std::int64_t LongestStep(const std::vector<StepWindow>& windows) {
    std::int64_t longest = 0;
    for (const StepWindow& w : windows) longest = std::max(longest, w.end_ns - w.begin_ns);
    return longest;
  }
  // Lets the last samples arrive, then drains the rings into stats: after 300 ms, and then for
  // as long as samples still come (a late receive thread only makes this longer).
  static void Settle(MonitorNode& node, MonitorStats& stats) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    while (Drain(node, stats, nullptr, 0) > 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  static MonitorStatsOptions StatsAt(double rate_hz) {
    MonitorStatsOptions o;
    o.rate_hz = rate_hz;
    return o;
  }
};

TEST_F(MonitorDdsTest, EveryTenthSampleDroppedIsTenPercentLost) {
  // GIVEN the monitor (keeping every sample raw: the first and last show the span of seqs it
  // saw) and a publisher that skips every 10th seq, on domain 61
  MonitorNode node(NodeOn(61));
  MonitorStatsOptions options = StatsAt(kRate_hz);
  options.raw_limit = 512;
  MonitorStats stats(options);
  dds::Participant participant(On(61, "pattern"));
  PatternOptions pattern;
  pattern.drop_every = 10;
  PatternSource source(participant, pattern);
  ASSERT_TRUE(source.WaitForReaders(1, kDiscovery));
  ASSERT_TRUE(Matched(node, false));
  // WHEN it publishes seqs 1..501 (the 50 multiples of 10 skipped)
  Publish(source, 501);
  Settle(node, stats);
  ASSERT_EQ(source.seq(), 501U);
  ASSERT_EQ(source.dropped(), 50U);
  // THEN on every sensor topic, compared with the sender's own counts (best effort may lose a
  // sample more, so no count is exact):
  for (const Topic t : {Topic::kAttitude, Topic::kBodyRate, Topic::kWheelTelemetry}) {
    const SequenceTracker q = stats.topic(t).sequence();
    const std::vector<RawSample>& raw = stats.topic(t).raw();
    ASSERT_EQ(raw.size(), q.received()) << TopicLabel(t);
    ASSERT_FALSE(raw.empty()) << TopicLabel(t);
    const std::uint64_t first = raw.front().seq;
    const std::uint64_t last = raw.back().seq;
    const std::uint64_t outside = (first - 1) + (source.seq() - last);
    // each seq the sender used was received, counted lost (a gap between two received seqs),
    // or lies outside the span the monitor saw (before its first or after its last sample);
    EXPECT_EQ(q.received() + q.lost() + outside, source.seq()) << TopicLabel(t);
    // and the monitor counted those before its first itself
    EXPECT_EQ(q.before_first(), first - 1) << TopicLabel(t);
    // no seq dropped by design was received, so all 50 are lost or outside, and each multiple
    // of 10 inside the span is counted lost (all 50 when the span is the whole stream), so at
    // least 9 % of the span (n / 10 - 1 of n seqs, n > 100);
    EXPECT_LE(q.received(), source.written()) << TopicLabel(t);
    EXPECT_GE(q.lost() + outside, source.dropped()) << TopicLabel(t);
    EXPECT_GE(q.lost(), last / 10 - (first - 1) / 10) << TopicLabel(t);
    EXPECT_GE(q.loss_fraction(), 0.09) << TopicLabel(t);
    // and nearly all that was written arrived (kMinReceivedShare).
    EXPECT_GE(static_cast<double>(q.received()), kMinReceivedShare * static_cast<double>(source.written()))
        << TopicLabel(t);
    EXPECT_EQ(q.duplicates_or_old(), 0U) << TopicLabel(t);
  }
  // The ring holds every sample of the run (4096 > 3 × 451) until Settle drains it.
  EXPECT_EQ(node.ring_dropped(), 0U);
}

TEST_F(MonitorDdsTest, BackDatedStampsShowAsThatAge) {
  // GIVEN a publisher whose stamps are 20 ms old when written, answering with commands, domain 62,
  // and the monitor keeping every attitude sample raw
  constexpr std::int64_t kDelay_ns = 20'000'000;
  MonitorNode node(NodeOn(62));
  MonitorStatsOptions options = StatsAt(kRate_hz);
  options.raw_limit = 256;
  MonitorStats stats(options);
  dds::Participant participant(On(62, "pattern"));
  PatternOptions pattern;
  pattern.stamp_delay_ns = kDelay_ns;
  pattern.with_commands = true;
  PatternSource source(participant, pattern);
  ASSERT_TRUE(source.WaitForReaders(1, kDiscovery));
  ASSERT_TRUE(Matched(node, true));
  // WHEN it publishes 200 steps
  const std::vector<StepWindow> steps = Publish(source, 200);
  Settle(node, stats);
  // THEN nearly every attitude sample arrived (kMinReceivedShare), and the age of each one is
  // its receive time less its stamp, which the source took 20 ms before a time within that
  // step's window: so never below 20 ms, and exactly as old as the stamp. (How long transport
  // took is a timing figure, left to the benchmarks: it grows on a loaded machine.)
  const TopicStats& attitude = stats.topic(Topic::kAttitude);
  const LogHistogram& age = attitude.age();
  ASSERT_GE(static_cast<double>(age.count()), kMinReceivedShare * 200.0);
  EXPECT_GE(age.min(), kDelay_ns);
  ASSERT_EQ(attitude.raw().size(), age.count());
  for (const RawSample& r : attitude.raw()) {
    ASSERT_GE(r.seq, 1U);
    ASSERT_LE(r.seq, steps.size());
    const StepWindow& w = steps[r.seq - 1];
    EXPECT_GE(r.rx_mono_ns, w.begin_ns) << "seq " << r.seq;
    EXPECT_GE(r.age_ns, r.rx_mono_ns - w.end_ns + kDelay_ns) << "seq " << r.seq;
    EXPECT_LE(r.age_ns, r.rx_mono_ns - w.begin_ns + kDelay_ns) << "seq " << r.seq;
  }
  // AND the command answering a 20 ms old attitude shows sensor → command made of 20 ms: both
  // stamps are taken in one step, so 20 ms plus at most the longest step.
  const LogHistogram& made = stats.end_to_end().sensor_to_command_made();
  ASSERT_GE(static_cast<double>(made.count()), kMinReceivedShare * 200.0);
  EXPECT_GE(made.min(), kDelay_ns);
  EXPECT_LE(made.max(), kDelay_ns + LongestStep(steps));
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
  const std::vector<StepWindow> steps = Publish(source, 200);
  Settle(node, stats);
  // THEN (nearly) every telemetry sample joined its command and that command's attitude
  // (kMinReceivedShare): the hops are recorded once per command, none negative, none longer
  // than the step that stamped them all, and the bus shows error active
  const EndToEnd& e = stats.end_to_end();
  ASSERT_GE(static_cast<double>(e.sensor_to_telemetry().count()), kMinReceivedShare * 200.0);
  EXPECT_EQ(e.command_to_frame().count(), e.command_to_telemetry().count());
  EXPECT_GE(e.command_to_frame().min(), 0);
  EXPECT_GE(e.frame_to_telemetry().min(), 0);
  EXPECT_GE(e.sensor_to_telemetry().min(), 0);
  EXPECT_LE(e.sensor_to_telemetry().max(), LongestStep(steps));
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
  // WHEN the writer stays alive but stops writing
  // THEN the monitor's reader reports a deadline miss for each 50 ms without data: 6 or more.
  // 12 periods pass in the first 600 ms, but Fast DDS's timer thread may run late on a loaded
  // machine, so the count is waited for (bounded at 10 s), not timed.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  while ((node.deadline_misses(Topic::kAttitude) - before < 6 ||
          node.deadline_misses(Topic::kBodyRate) < 6) &&
         std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_GE(node.deadline_misses(Topic::kAttitude) - before, 6U);
  EXPECT_GE(node.deadline_misses(Topic::kBodyRate), 6U);
}

TEST_F(MonitorDdsTest, LoopTimingSamplesBecomeProcessTiming) {
  // GIVEN a writer of adcs/loop_timing as "controller" with known window values, domain 64
  MonitorNode node(NodeOn(64));
  MonitorStats stats(StatsAt(kRate_hz));
  dds::Participant participant(On(64, "controller"));
  dds::Writer<adcs::msg::LoopTimingPubSubType> writer(participant, idl::kLoopTimingTopic, adcs::idl::qos::kTimingWriter);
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
  // THEN one process "controller" with 3 samples, the exact worst wake-up and the overrun. The
  // counts are exact although best effort: on loopback a sample is lost only when the reader's
  // receive socket buffer (hundreds of kB) overflows, which 3 samples of a few hundred bytes
  // cannot do, however late the receive thread runs; Settle waits for it.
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
  // THEN the summary counts the pattern's gaps, compared with the sender's own counts: the
  // span it saw (received + lost) lies within the seqs sent, and any run of n consecutive seqs
  // holds at least n / 5 multiples of 5, all lost by design. Best effort may lose a sample more,
  // so the counts are bounds: received at least kMinReceivedShare of what was written (the
  // runner's 1.5 s covers the 1 s of publishing).
  const auto lost = summary["topics"]["attitude"]["lost"].get<std::uint64_t>();
  const auto received = summary["topics"]["attitude"]["received"].get<std::uint64_t>();
  EXPECT_LE(received + lost, source.seq());
  EXPECT_LE(received, source.written());
  EXPECT_GE(lost, (received + lost) / 5);
  EXPECT_GE(static_cast<double>(received), kMinReceivedShare * static_cast<double>(source.written()));
  // and the files exist with their headers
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
