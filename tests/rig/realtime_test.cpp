// A shortened nominal case in realtime: converges, with no deadline misses on an idle machine.
// With ADCS_TEST_RIG=FILE (ctest's netns.realtime_three_hosts, tests/netns/CMakeLists.txt) the
// same run and checks go through `deploy/hil run --rig FILE`: each process on its own
// namespaced host, found through the rig's discovery servers.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <string>

#include "child_process.h"

namespace adcs::rigtest {
namespace {

// Offline at 100 Hz the error is 3.2 deg at 40 s (120 deg at t = 0); the realtime loop adds
// about one control period of delay, which changes this little.
constexpr double kMaxFinalErrorAt40s_deg = 5.0;
// The slack of the tightest deadline (deploy/qos/adcs_qos.xml): the sensor and command writers
// offer 40 ms at a 10 ms period, so a loop woken more than 30 ms late can make its writers
// miss, through no fault of the rig.
constexpr double kDeadlineSlack_ns = 40e6 - 10e6;
// With such a stall the misses are still few: 1 % of the 4000 samples of each of 3 topics
// (a wrong deadline or a stalled stream gives thousands).
constexpr int kMaxMissesWithStalls = 120;
// Offline (deploy/report/results/table.md) this case settles into the 2 % band at 48 s, so a
// 40 s run has not settled; and |S(0)| of the first command is of order 1, which the
// power-rate law takes tens of seconds (33 s offline) to bring below 1e-3.
constexpr double kMinReachingTime_s = 1.0;
// When the plant leaves at the end, the controller goes to safe mode: one episode. Through a
// discovery server (--rig) the news that the plant left comes later than the 50 ms deadline,
// so the controller's input readers also miss their deadline every 50 ms until it stops (12
// misses seen once: 3 topics x 4 periods). Across hosts the misses are therefore checked
// through the episodes: a miss during the run opens a safe-mode episode of its own.
constexpr int kEndOfRunEpisodes = 1;

// This test needs a quiet machine and can't be restated: its point is the realtime figures
// (no zero-torque episode, no deadline miss, the controller's answer phase), which other load
// on the 2 cores changes. So it has its own binary and RUN_SERIAL (tests/rig/CMakeLists.txt):
// ctest runs nothing beside it. Its processes take SCHED_FIFO where allowed, which CPU-bound
// SCHED_OTHER load beside ctest (stress-ng --cpu 1) does not preempt. What nothing here can
// prevent is the VM's host stopping it (a SCHED_FIFO loop woken 38 ms late was seen in a CI run
// with nothing beside the test): the zero counts are required only when both loops' worst
// cycle lateness (wake-up latency + execution time, which they measure themselves) stayed
// within the deadline slack.
TEST(RealtimeTest, ShortNominalCaseConvergesWithoutDeadlineMisses) {
  // GIVEN the nominal scenario cut to 40 s, 100 Hz, SCHED_FIFO where allowed
  const char* rig = std::getenv("ADCS_TEST_RIG");
  const std::string dir = FreshDir(rig != nullptr ? "realtime_rig" : "realtime");
  std::vector<std::string> argv{SourcePath("deploy/hil"), "run", "--scenario",
                                SourcePath("deploy/scenarios/nominal.yaml"), "--controller",
                                SourcePath("deploy/controllers/pd_smc.yaml"), "--clock",
                                "realtime", "--rate-hz", "100", "--duration", "40", "--domain",
                                "107", "--out", dir, "--build-dir", ADCS_BIN_DIR};
  if (rig != nullptr) argv.insert(argv.end(), {"--rig", rig});
  ChildProcess hil(argv, dir + "/hil.log");
  // WHEN it runs to the end
  ASSERT_EQ(hil.Wait(std::chrono::seconds(120)), 0) << hil.Log();
  const std::string run = RunFolderOf(hil.Log());
  ASSERT_FALSE(run.empty()) << hil.Log();

  // THEN the attitude converged
  const auto metrics = nlohmann::json::parse(ReadFile(run + "/metrics.json"))["values"];
  EXPECT_LT(metrics["final_attitude_error_deg"].get<double>(), kMaxFinalErrorAt40s_deg);
  // and the events that did not happen are reported as such: not as the run's end (settling)
  // nor as t = 0 (reaching, from the S = 0 rows before the first command).
  const auto report = nlohmann::json::parse(ReadFile(run + "/metrics.json"));
  EXPECT_TRUE(metrics["settling_time_2pct_s"].is_null()) << report.dump(2);
  EXPECT_TRUE(report["not_happened"].contains("settling_time_2pct_s")) << report.dump(2);
  if (!metrics["reaching_time_s"].is_null()) {
    EXPECT_GT(metrics["reaching_time_s"].get<double>(), kMinReachingTime_s) << report.dump(2);
  }
  // and, unless a loop was held up past the deadline slack, the plant never lost the command
  // stream nor missed a sensor deadline, and the controller missed no input deadline.
  const auto plant = nlohmann::json::parse(ReadFile(run + "/plant_stats.json"));
  const auto controller = nlohmann::json::parse(ReadFile(run + "/controller_stats.json"));
  EXPECT_EQ(plant["completed"], true);
  EXPECT_EQ(plant["recorded_steps"], 40000);
  // A cycle ends at most (worst wake-up latency + worst execution time) after its due time.
  const auto worst_late_ns = [](const nlohmann::json& stats) {
    return stats["timing"]["wake_latency_ns"]["max"].get<double>() +
           stats["timing"]["exec_ns"]["max"].get<double>();
  };
  const double worst_ns = std::max(worst_late_ns(plant), worst_late_ns(controller));
  const bool stalled = worst_ns > kDeadlineSlack_ns;
  ::testing::Test::RecordProperty("worst_cycle_lateness_ns", std::to_string(worst_ns));
  const int allowed = stalled ? kMaxMissesWithStalls : 0;
  if (stalled) std::cout << "a loop cycle ended " << worst_ns * 1e-6 << " ms late: misses allowed\n";
  EXPECT_LE(plant["zero_torque_episodes"].get<int>(), allowed) << plant.dump(2);
  EXPECT_LE(plant["command_deadline_misses"].get<int>(), allowed) << plant.dump(2);
  EXPECT_LE(plant["sensor_offered_deadline_misses"].get<int>(), allowed) << plant.dump(2);
  if (rig == nullptr) {
    EXPECT_LE(controller["deadline_misses"].get<int>(), allowed) << controller.dump(2);
  }
  EXPECT_LE(controller["safe_mode_episodes"].get<int>(), allowed + kEndOfRunEpisodes)
      << controller.dump(2);
  // The controller answered each sample about --phase-us (500 µs) after the plant took it: its
  // loop wakes at that phase after the plant's sensor instants. A loop at no particular phase
  // answers anywhere in the 10 ms period, 5 ms at the median.
  const auto answer_ns = plant["loop_round_trip_ns"];
  EXPECT_GE(answer_ns["p50"].get<double>(), 500e3) << answer_ns.dump();
  EXPECT_LT(answer_ns["p50"].get<double>(), 1500e3) << answer_ns.dump();
  EXPECT_GE(controller["commands"].get<int>(), 3900);
  // Across hosts: every command crossed the controller host's link (a datagram each at least;
  // shared memory would have bypassed it).
  if (rig != nullptr) {
    const auto network = nlohmann::json::parse(ReadFile(run + "/network.json"));
    EXPECT_GE(network["flight"]["tx_packets"].get<long>(), controller["commands"].get<long>())
        << network.dump(2);
  }
}

}  // namespace
}  // namespace adcs::rigtest
