// The controller's RT loop thread allocates nothing once running (the real ControllerNode,
// in-process, against a real Fast DDS participant feeding it valid data).
#include <gtest/gtest.h>

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <dirent.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <utility>

#include "adcs/dds/qos_file.h"
#include "adcs/rt/cyclic_loop.h"
#include "child_process.h"
#include "controller_node.h"
#include "eventually.h"
#include "multisat_controller_node.h"
#include "multisat_plant_node.h"
#include "plant_node.h"
#include "fake_plant.h"
#include "thread_allocation_counter.h"

namespace adcs::rigtest {
namespace {

using std::chrono::milliseconds;
using test_support::Eventually;

// On a loaded machine threads start and run late, never early: poll, every 10 ms.
constexpr milliseconds kPoll{10};

TEST(LoopAllocationTest, TheCounterSeesAnAllocatingLoop) {
  // GIVEN a loop whose body allocates every cycle (proves the counter is not blind)
  rt::RtOptions options;
  options.fifo_priority = 0;
  options.lock_memory = false;
  rt::CyclicLoop loop(1'000'000, options);
  static std::atomic<int*> sink{nullptr};  // an atomic store: the allocation cannot be elided
  loop.Start([](std::int64_t) {
    sink.store(new int(1));
    delete sink.exchange(nullptr);
    return false;
  });
  // THEN its allocations are counted: more than 10, waited for (10 cycles take 10 ms on a quiet
  // machine; a starved SCHED_OTHER loop thread only takes longer).
  EXPECT_TRUE(Eventually([] { return AllocationsOfThread(rt::CyclicLoop::kThreadName) > 10; },
                         milliseconds(10000), kPoll))
      << AllocationsOfThread(rt::CyclicLoop::kThreadName);
  loop.RequestStop();
  loop.Join();
}

TEST(LoopAllocationTest, ControllerLoopAllocatesNothingWhileClosingTheLoop) {
  // GIVEN the real controller node at 1 kHz, fed valid samples by a test participant. With
  // both in one process Fast DDS would deliver each command to the test's reader on the
  // writer's thread (intra-process delivery), charging the reader's allocations to the loop;
  // between processes that never happens, so turn it off here.
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  dds::LoadQosFile(SourcePath("deploy/qos/adcs_qos.xml"));
  controller::ControllerOptions options;
  options.rig.participant.domain_id = 114;
  options.rig.rate_hz = 1000.0;
  options.rig.rt.fifo_priority = 0;
  options.rig.rt.lock_memory = false;
  options.controller_file = SourcePath("deploy/controllers/pd_smc.yaml");
  options.scenario_file = SourcePath("deploy/scenarios/nominal.yaml");
  options.duration_s = 4.0;
  controller::ControllerNode node(options);
  std::thread runner([&] { node.Run(); });
  FakePlant plant(114);
  ASSERT_TRUE(plant.WaitForController(milliseconds(20000)));
  std::uint64_t seq = plant.Stream(1, milliseconds(1000), {});  // warm-up
  // WHEN it runs for another 1.5 s
  const long before = AllocationsOfThread(rt::CyclicLoop::kThreadName);
  plant.Stream(seq, milliseconds(1500), {});
  const long after = AllocationsOfThread(rt::CyclicLoop::kThreadName);
  const auto commands = plant.Commands();
  runner.join();
  // THEN the loop thread existed, closed the loop (non-zero torque), and allocated nothing.
  ASSERT_GE(before, 0) << "no thread named " << rt::CyclicLoop::kThreadName;
  EXPECT_TRUE(std::any_of(commands.begin(), commands.end(),
                          [](const SeenCommand& c) { return !IsZero(c) && !c.safe_mode; }));
  EXPECT_EQ(after - before, 0) << "heap allocations on the RT loop thread";
}

// plant_sim's and the controller's nodes closing the loop in realtime, in-process (intra-process
// delivery off as above), both loop threads named adcs_rt_loop, on participant profile `profile`.
struct LoopRun {
  bool both_running{false};  // two loop threads appeared
  bool completed{false};     // the plant ran its 4 s
  long window{-1};           // allocations in 1.5 s after a 0.5 s warm-up (-1: no loop thread)
  long whole{-1};            // from the loops' start to the last poll (10 ms) before one ended
};

// satellites > 1: the shared layout (plant_sim and controller --satellites N).
LoopRun RunPlantAndController(const std::string& profile, int domain, std::uint32_t satellites = 1) {
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  dds::LoadQosFile(SourcePath("deploy/qos/adcs_qos.xml"));
  controller::ControllerOptions c;
  c.rig.participant.domain_id = domain;
  c.rig.participant.profile = profile;
  c.rig.rt.fifo_priority = 0;
  c.rig.rt.lock_memory = false;
  c.controller_file = SourcePath("deploy/controllers/pd_smc.yaml");
  c.scenario_file = SourcePath("deploy/scenarios/nominal.yaml");
  c.duration_s = 5.0;
  plant_node::PlantOptions p;
  p.rig = c.rig;
  p.scenario_file = c.scenario_file;
  // Its own folder per layout: ctest -j runs the two tests side by side, and FreshDir empties it.
  p.out_dir = FreshDir(satellites == 1 ? "alloc_plant" : "alloc_shared_plant");
  p.duration_s = 4.0;
  std::unique_ptr<controller::ControllerNode> controller_node;
  std::unique_ptr<controller::MultisatControllerNode> shared_controller;
  std::unique_ptr<plant_node::PlantNode> plant;
  std::unique_ptr<plant_node::MultisatPlantNode> shared_plant;
  if (satellites == 1) {
    controller_node = std::make_unique<controller::ControllerNode>(c);
    plant = std::make_unique<plant_node::PlantNode>(p);
  } else {
    shared_controller = std::make_unique<controller::MultisatControllerNode>(c, satellites);
    shared_plant = std::make_unique<plant_node::MultisatPlantNode>(p, satellites);
  }
  std::thread controller_runner([&] {
    if (controller_node) controller_node->Run(); else shared_controller->Run();
  });
  LoopRun run;
  std::thread plant_runner([&] {
    run.completed = (plant ? plant->Run() : shared_plant->Run()) == dds::Outcome::kDone;
  });
  // Each loop starts once discovery matched the other: waited for, since that takes longer on
  // a loaded machine. The window is well inside the plant's 4 s.
  run.both_running = Eventually(
      [] { return ThreadsNamed(rt::CyclicLoop::kThreadName) == 2; }, milliseconds(20000), kPoll);
  std::this_thread::sleep_for(milliseconds(500));
  const long before = AllocationsOfThread(rt::CyclicLoop::kThreadName);
  std::this_thread::sleep_for(milliseconds(1500));
  const long after = AllocationsOfThread(rt::CyclicLoop::kThreadName);
  if (before >= 0 && after >= 0) run.window = after - before;
  run.whole = after;
  while (run.both_running && ThreadsNamed(rt::CyclicLoop::kThreadName) == 2) {
    const long now = AllocationsOfThread(rt::CyclicLoop::kThreadName);
    if (ThreadsNamed(rt::CyclicLoop::kThreadName) == 2) run.whole = std::max(run.whole, now);
    std::this_thread::sleep_for(milliseconds(10));
  }
  plant_runner.join();
  controller_runner.join();
  return run;
}

TEST(LoopAllocationTest, PlantAndControllerLoopsAllocateNothingTogether) {
  // GIVEN plant_sim's and the controller's nodes closing the loop in realtime over UDPv4
  // WHEN both loops run for 1.5 s after a 0.5 s warm-up
  const LoopRun run = RunPlantAndController(idl::qos::kUdpLoopback, 115);
  // THEN the loops ran and their threads made no heap allocation in that window.
  ASSERT_TRUE(run.both_running) << "not two threads named " << rt::CyclicLoop::kThreadName;
  ASSERT_GE(run.window, 0) << "no thread named " << rt::CyclicLoop::kThreadName;
  EXPECT_TRUE(run.completed);
  EXPECT_EQ(run.window, 0) << "heap allocations on the RT loop threads";
}

TEST(LoopAllocationTest, SharedPlantAndControllerLoopsAllocateNothingFor12Satellites) {
  // GIVEN plant_sim and controller --satellites 12 (the shared layout) closing 12 loops
  // WHEN both loops run for 1.5 s after a 0.5 s warm-up (each instance's first write is in it)
  const LoopRun run = RunPlantAndController(idl::qos::kUdpLoopback, 153, 12);
  // THEN the loops ran and their threads made no heap allocation in that window.
  ASSERT_TRUE(run.both_running) << "not two threads named " << rt::CyclicLoop::kThreadName;
  ASSERT_GE(run.window, 0) << "no thread named " << rt::CyclicLoop::kThreadName;
  EXPECT_TRUE(run.completed);
  EXPECT_EQ(run.window, 0) << "heap allocations on the RT loop threads";
}

// Count mode, not a test: with ADCS_LOOP_ALLOC_PROFILE=<participant profile> set, the binary
// also has LoopAllocationCount.PlantAndControllerRealtimeRun, which runs the loop above on that
// profile (DDS domain $ADCS_LOOP_ALLOC_DOMAIN, default 160; $ADCS_LOOP_ALLOC_QOS, if set, is a
// QoS file loaded beside deploy/qos/adcs_qos.xml) and prints the counts on one line:
//   loop-allocations: profile <p> window <n> whole <n> completed <0|1>
// It fails only when the loops did not run. deploy/bench/loop-allocations.sh drives it. Without
// the variable the test does not exist, so ctest never lists it.
class LoopAllocationCount : public ::testing::Test {
 public:
  explicit LoopAllocationCount(std::string profile) : profile_(std::move(profile)) {}
  void TestBody() override {
    if (const char* qos = std::getenv("ADCS_LOOP_ALLOC_QOS"); qos != nullptr && *qos != '\0') {
      dds::LoadQosFile(qos);
    }
    const char* domain = std::getenv("ADCS_LOOP_ALLOC_DOMAIN");
    const LoopRun run = RunPlantAndController(profile_, domain != nullptr ? std::atoi(domain) : 160);
    std::printf("loop-allocations: profile %s window %ld whole %ld completed %d\n",
                profile_.c_str(), run.window, run.whole, run.completed ? 1 : 0);
    ASSERT_TRUE(run.both_running) << "not two threads named " << rt::CyclicLoop::kThreadName;
    ASSERT_GE(run.window, 0) << "no thread named " << rt::CyclicLoop::kThreadName;
  }

 private:
  std::string profile_;
};

[[maybe_unused]] const bool kCountModeRegistered = [] {
  const char* profile = std::getenv("ADCS_LOOP_ALLOC_PROFILE");
  if (profile == nullptr || *profile == '\0') return false;
  const std::string name(profile);
  ::testing::RegisterTest("LoopAllocationCount", "PlantAndControllerRealtimeRun", nullptr,
                          nullptr, __FILE__, __LINE__,
                          [name]() -> ::testing::Test* { return new LoopAllocationCount(name); });
  return true;
}();

}  // namespace
}  // namespace adcs::rigtest
