// One monitor of satellites 1..3 against real Fast DDS publishers of known patterns (UDPv4
// loopback, domains 75 and 76): each satellite's samples land in its own statistics, each one's
// deadline misses are its own, and a stranger's (satellite 4) reach none.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>
#include <vector>

#include "adcs/dds/qos_file.h"
#include "adcs/idl/topics.h"
#include "adcs/monitor/constellation_stats.h"
#include "adcs/monitor/monitor_node.h"
#include "adcs/monitor/monitor_runner.h"
#include "adcs/monitor/pattern_source.h"
#include "adcs/rt/clock.h"

namespace adcs::monitor {
namespace {

constexpr double kRate_hz = 200.0;
constexpr std::int64_t kPeriod_ns = 5'000'000;
constexpr auto kDiscovery = std::chrono::seconds(10);
constexpr std::uint32_t kSatellites = 3;
// As in monitor_dds_test.cpp: best effort on loopback loses a sample only when the monitor's
// receive thread is starved for long; at least this share of what was written must arrive.
constexpr double kMinReceivedShare = 0.8;
constexpr Topic kSensorTopics[] = {Topic::kAttitude, Topic::kBodyRate, Topic::kWheelTelemetry};

class MonitorSatellitesDdsTest : public ::testing::Test {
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
    o.satellites = kSatellites;
    return o;
  }
  // One pattern source per satellite id on one participant.
  static std::vector<std::unique_ptr<PatternSource>> Sources(dds::Participant& p,
                                                             std::vector<std::uint32_t> ids) {
    std::vector<std::unique_ptr<PatternSource>> sources;
    for (const std::uint32_t id : ids) {
      PatternOptions o;
      o.satellite_id = id;
      sources.push_back(std::make_unique<PatternSource>(p, o));
    }
    return sources;
  }
  static bool Matched(const MonitorNode& node, int writers) {
    const auto end = std::chrono::steady_clock::now() + kDiscovery;
    while (std::chrono::steady_clock::now() < end) {
      if (node.matched(Topic::kAttitude) >= writers && node.matched(Topic::kBodyRate) >= writers &&
          node.matched(Topic::kWheelTelemetry) >= writers) {
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  // `steps` steps at kRate_hz, paced on absolute deadlines, of the sources whose `active` is set.
  static void Publish(std::vector<std::unique_ptr<PatternSource>>& sources,
                      const std::vector<bool>& active, int steps) {
    std::int64_t next = rt::NowNs();
    for (int i = 0; i < steps; ++i) {
      rt::SleepUntil(next);
      for (std::size_t s = 0; s < sources.size(); ++s) {
        if (active[s]) sources[s]->Step();
      }
      next += kPeriod_ns;
    }
  }
};

TEST_F(MonitorSatellitesDdsTest, OnlyTheSatelliteThatStoppedMissesItsDeadlines) {
  // GIVEN the monitor of satellites 1..3 (every sample kept raw) and publishers of satellites
  // 1, 2, 3 and 4 (a stranger, outside 1..3) on domain 75
  MonitorNode node(NodeOn(75));
  MonitorStatsOptions options;
  options.rate_hz = kRate_hz;
  options.raw_limit = 512;
  ConstellationStats stats(options, kSatellites);
  dds::Participant participant(On(75, "pattern"));
  auto sources = Sources(participant, {1, 2, 3, 4});
  for (const auto& s : sources) ASSERT_TRUE(s->WaitForReaders(1, kDiscovery));
  ASSERT_TRUE(Matched(node, 4));
  // WHEN all four publish 100 steps, then satellites 2 and 4 stop (their writers stay) while
  // 1 and 3 go on, until satellite 2's instance has missed 6 deadlines of 50 ms (0.6 s or more:
  // Fast DDS's timer thread may run late on a loaded machine, so the count is waited for,
  // bounded at 10 s)
  Publish(sources, {true, true, true, true}, 100);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  int steps_after = 0;
  while ((steps_after < 120 || node.satellite_deadline_misses(Topic::kAttitude, 2) < 6 ||
          node.satellite_deadline_misses(Topic::kBodyRate, 2) < 6) &&
         std::chrono::steady_clock::now() < end) {
    Publish(sources, {true, false, true, false}, 20);
    steps_after += 20;
  }
  std::array<std::array<std::uint64_t, kSatellites + 1>, kStreamCount> misses{};
  for (const Topic t : kSensorTopics) {
    for (std::uint32_t id = 1; id <= kSatellites; ++id) {
      misses[Index(t)][id] = node.satellite_deadline_misses(t, id);
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  while (Drain(node, stats, {}, 0) > 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  // THEN satellite 2 missed its deadlines on every sensor topic, and satellites 1 and 3, which
  // kept writing every 5 ms, did not (at most 2: a host stall of over 50 ms in the publisher
  // is a true miss; a miss of 2's or 4's instance counted for them would make as many as 2's);
  for (const Topic t : kSensorTopics) {
    EXPECT_GE(misses[Index(t)][2], 6U) << TopicLabel(t);
    EXPECT_LE(misses[Index(t)][1], 2U) << TopicLabel(t);
    EXPECT_LE(misses[Index(t)][3], 2U) << TopicLabel(t);
  }
  // each satellite's received samples are its sender's own: every seq it used was received,
  // counted lost, or lies outside the span seen (best effort may lose some, so bounds);
  for (std::uint32_t id = 1; id <= kSatellites; ++id) {
    const PatternSource& source = *sources[id - 1];
    for (const Topic t : kSensorTopics) {
      const TopicStats& s = stats.satellite(id).topic(t);
      const SequenceTracker q = s.sequence();
      ASSERT_EQ(s.raw().size(), q.received()) << id << " " << TopicLabel(t);
      ASSERT_FALSE(s.raw().empty()) << id << " " << TopicLabel(t);
      const std::uint64_t outside = (s.raw().front().seq - 1) + (source.seq() - s.raw().back().seq);
      EXPECT_EQ(q.received() + q.lost() + outside, source.seq()) << id << " " << TopicLabel(t);
      EXPECT_LE(q.received(), source.written()) << id << " " << TopicLabel(t);
      EXPECT_GE(static_cast<double>(q.received()),
                kMinReceivedShare * static_cast<double>(source.written()))
          << id << " " << TopicLabel(t);
      EXPECT_EQ(q.duplicates_or_old(), 0U) << id << " " << TopicLabel(t);
      EXPECT_EQ(s.writers(), 1U) << id << " " << TopicLabel(t);
      EXPECT_EQ(s.wrong_satellite(), 0U) << id << " " << TopicLabel(t);
    }
  }
  EXPECT_EQ(sources[1]->seq(), 100U);
  // and satellite 4's samples are counted outside 1..3, never in a satellite's statistics.
  for (const Topic t : kSensorTopics) {
    EXPECT_LE(stats.outside(t), sources[3]->written()) << TopicLabel(t);
    EXPECT_GE(static_cast<double>(stats.outside(t)),
              kMinReceivedShare * static_cast<double>(sources[3]->written()))
        << TopicLabel(t);
  }
  EXPECT_EQ(node.ring_dropped(), 0U);
}

TEST_F(MonitorSatellitesDdsTest, RunnerWritesOneRowPerSatelliteAndTheTotals) {
  // GIVEN the runner of satellites 1..3 for 1.5 s on domain 76 and publishers of all three
  MonitorNode node(NodeOn(76));
  const std::string out = ::testing::TempDir() + "/adcs_monitor_satellites_test";
  std::filesystem::remove_all(out);
  RunnerOptions runner_options;
  runner_options.out_dir = out;
  runner_options.duration_s = 1.5;
  runner_options.screen = ScreenMode::kQuiet;
  MonitorStatsOptions stats_options;
  stats_options.rate_hz = kRate_hz;
  MonitorRunner runner(node, stats_options, kSatellites, runner_options);
  dds::Participant participant(On(76, "pattern"));
  auto sources = Sources(participant, {1, 2, 3});
  for (const auto& s : sources) ASSERT_TRUE(s->WaitForReaders(1, kDiscovery));
  ASSERT_TRUE(Matched(node, 3));
  std::atomic<bool> stop{false};
  std::thread publisher([&] { Publish(sources, {true, true, true}, 200); });
  // WHEN it runs to its duration
  const nlohmann::json summary = runner.Run(stop);
  publisher.join();
  // THEN the summary has one entry per satellite, each within its sender's counts, and the
  // totals are their sums
  ASSERT_EQ(summary["satellites"].size(), kSatellites);
  std::uint64_t received = 0;
  for (std::uint32_t id = 1; id <= kSatellites; ++id) {
    const nlohmann::json& row = summary["satellites"][id - 1];
    EXPECT_EQ(row["satellite"], std::to_string(id));
    const auto r = row["attitude_received"].get<std::uint64_t>();
    EXPECT_LE(r + row["attitude_lost"].get<std::uint64_t>(), sources[id - 1]->seq());
    EXPECT_GE(static_cast<double>(r), kMinReceivedShare * static_cast<double>(sources[id - 1]->written()));
    received += r;
    // and each satellite's own summary, in the one-satellite schema, says the same
    std::ifstream in(out + "/satellite-" + std::to_string(id) + "/monitor_summary.json");
    const nlohmann::json own = nlohmann::json::parse(in);
    EXPECT_EQ(own["satellite_id"], id);
    EXPECT_EQ(own["topics"]["attitude"]["received"], r);
  }
  EXPECT_EQ(summary["total"]["attitude_received"], received);
  EXPECT_EQ(summary["total"]["wrong_satellite"], 0U);
  // and the files exist: the table has its header, three rows and the totals.
  std::ifstream table(out + "/monitor_satellites.csv");
  std::vector<std::string> lines;
  for (std::string line; std::getline(table, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 5U);
  EXPECT_EQ(lines[0], SatellitesCsvHeader());
  EXPECT_EQ(lines[4].rfind("total,", 0), 0U);
  for (const std::string file : {"/monitor_topics.csv", "/satellite-1/monitor_histograms.csv",
                                 "/satellite-3/monitor_loop_timing.csv"}) {
    std::ifstream in(out + file);
    std::string header;
    EXPECT_TRUE(std::getline(in, header) && !header.empty()) << file;
  }
}

}  // namespace
}  // namespace adcs::monitor
