// The bridge's and the emulator's hot path on vcan0 (BridgeCore::RunCommand and RunCycle,
// WheelEmulator::Cycle): no heap allocation, no mutex lock, no log line and no exception over
// 3 000 cycles that pass through commands, rejected commands, the command watchdog, a wheel
// that goes silent and comes back, and speed mode.
#include <gtest/gtest.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

#include "adcs/rt/clock.h"
#include "adcs/wheel/core/bridge_core.h"
#include "adcs/wheel/emulator/emulator_report.h"
#include "adcs/wheel/emulator/wheel_emulator.h"
#include "adcs/wheel/profile/wheel_profile.h"
#include "adcs/wheel/protocol/signal_table.h"
#include "allocation_counter.h"

namespace adcs::wheel {
namespace {

// No exception can leave the hot path: each function is noexcept (a throw would terminate).
static_assert(noexcept(std::declval<BridgeCore&>().RunCycle(std::declval<CanSocket&>(), 0)));
static_assert(noexcept(std::declval<BridgeCore&>().RunCommand(std::declval<CanSocket&>(), 0)));
static_assert(noexcept(std::declval<BridgeCore&>().OnCommand(ReceivedTorqueCommand{}, 0)));
static_assert(noexcept(std::declval<WheelEmulator&>().Cycle(std::declval<CanSocket&>())));

// Counts every message that reaches a sink, whatever its level.
class CountingSink : public spdlog::sinks::base_sink<spdlog::details::null_mutex> {
 public:
  std::atomic<long> messages{0};

 protected:
  void sink_it_(const spdlog::details::log_msg&) override { messages.fetch_add(1); }
  void flush_() override {}
};

constexpr std::int64_t kPeriod_ns = 1'000'000;

// The cycles of one profile: a bridge core and the emulator on vcan0, stepped in turn on
// this thread. Returns what the hot path did while the counters were armed.
struct HotPathUse {
  long allocations{0};
  long mutex_locks{0};
  long log_messages{0};
  std::uint64_t frames_sent{0};
  BridgeStatus status{};
};

HotPathUse RunCycles(const std::string& profile_file, int cycles) {
  const WheelProfile profile = LoadWheelProfile(std::string(ADCS_DEPLOY_DIR) + "/wheels/" + profile_file);
  EmulatorConfig emulator_config{};
  emulator_config.profile = profile;
  emulator_config.step_s = 0.001;
  emulator_config.motion_period_s = 0.001;
  CanSocketOptions emulator_socket_options{};
  emulator_socket_options.filters = EmulatorFilters();
  CanSocket emulator_socket(emulator_socket_options);
  WheelEmulator emulator(emulator_config);

  CanSocketOptions bridge_socket_options{};
  bridge_socket_options.filters = {can_filter{kWheelMotionMsg.base_id, 0x7E0U}};
  CanSocket bridge_socket(bridge_socket_options);
  BridgeCoreConfig config{};
  config.command_period_ns = kPeriod_ns;
  config.watchdog_deadline_ns = 20 * kPeriod_ns;
  config.telemetry_timeout_ns = 20 * kPeriod_ns;
  config.heartbeat_period_ns = 100 * kPeriod_ns;
  const std::int64_t start_ns = rt::NowNs();
  BridgeCore core(config, profile, start_ns);

  auto sink = std::make_shared<CountingSink>();
  auto logger = std::make_shared<spdlog::logger>("hot_path", sink);
  logger->set_level(spdlog::level::trace);
  const auto previous = spdlog::default_logger();
  spdlog::set_default_logger(logger);

  // One cycle as the bridge node and the emulator run it: a command now and then, the
  // command frames, the emulator's step, the bridge's receive and telemetry cycle.
  std::int64_t now_ns = start_ns;
  std::uint64_t seq = 0;
  const auto cycle = [&](int i) {
    now_ns += kPeriod_ns;
    const int phase = i % 1000;
    if (phase < 400 && i % 10 == 0) {  // commands at 100 Hz
      const double t = 0.05 * std::sin(0.01 * i);
      core.OnCommand(ReceivedTorqueCommand{{t, -t, 0.5 * t}, {}, ++seq}, now_ns);
      core.RunCommand(bridge_socket, now_ns);
    } else if (phase >= 400 && phase < 450 && i % 10 == 0) {  // rejected: NaN, repeated seq
      constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
      core.OnCommand(ReceivedTorqueCommand{{kNan, 0.0, 0.0}, {}, ++seq}, now_ns);
      core.OnCommand(ReceivedTorqueCommand{{0.01, 0.0, 0.0}, {}, ++seq}, now_ns);
      core.OnCommand(ReceivedTorqueCommand{{0.02, 0.0, 0.0}, {}, seq}, now_ns);  // not newer
    }  // 450..999: no command, the watchdog trips and the bridge sends zero torque
    if (phase < 700 || phase >= 800) emulator.Cycle(emulator_socket);  // 700..799: wheels silent
    core.RunCycle(bridge_socket, now_ns);
  };
  for (int i = 0; i < 1000; ++i) cycle(i);  // warm-up: first-frame and first-fault paths

  HotPathUse use;
  const long logged_before = sink->messages.load();
  const test_support::ThisThreadCounter counter;
  for (int i = 1000; i < 1000 + cycles; ++i) cycle(i);
  use.allocations = counter.allocations();
  use.mutex_locks = counter.mutex_locks();
  use.log_messages = sink->messages.load() - logged_before;

  spdlog::set_default_logger(previous);
  use.frames_sent = bridge_socket.counters().sent;
  use.status = core.status();
  return use;
}

void ExpectClean(const HotPathUse& use) {
  EXPECT_EQ(use.allocations, 0);
  if (test_support::kCountsMallocAndLocks) {
    EXPECT_EQ(use.mutex_locks, 0);
  }
  EXPECT_EQ(use.log_messages, 0);
  // The cycles did reach the paths named above (the counters are the bridge's own).
  EXPECT_GT(use.frames_sent, 1000U);
  EXPECT_GT(use.status.watchdog_trips, 1U);
  EXPECT_GT(use.status.commands_not_finite, 0U);
  EXPECT_GT(use.status.commands_not_newer, 0U);
  EXPECT_GT(use.status.wheel_presences, 3U) << "the wheels never came back after the silence";
}

TEST(HotPathVcanTest, TorqueModeBridgeAndEmulatorNeitherAllocateNorLockNorLog) {
  ExpectClean(RunCycles("torque_mode.yaml", 3000));
}

TEST(HotPathVcanTest, SpeedModeBridgeAndEmulatorNeitherAllocateNorLockNorLog) {
  ExpectClean(RunCycles("speed_mode.yaml", 3000));
}

TEST(HotPathVcanTest, TheCountersSeeAllocationsLocksAndLogs) {
  // The same counters, armed around code that does each once (proves they are not blind).
  auto sink = std::make_shared<CountingSink>();
  spdlog::logger logger("probe", sink);
  static std::atomic<void*> keep{nullptr};  // an atomic store: the allocation cannot be elided
  const test_support::ThisThreadCounter counter;
  keep.store(new int(1));
  delete static_cast<int*>(keep.exchange(nullptr));
  logger.info("one line");
  EXPECT_GE(counter.allocations(), 1);
  EXPECT_EQ(sink->messages.load(), 1);
  if (test_support::kCountsMallocAndLocks) {
    std::mutex m;
    m.lock();
    m.unlock();
    keep.store(std::malloc(16));
    std::free(keep.exchange(nullptr));
    EXPECT_GE(counter.mutex_locks(), 1);
    EXPECT_GE(counter.allocations(), 2);
  }
}

}  // namespace
}  // namespace adcs::wheel
