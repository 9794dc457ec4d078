#include "adcs/wheel/core/bridge_core.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <thread>

#include "adcs/rt/clock.h"
#include "adcs/wheel/protocol/codec.h"
#include "adcs/wheel/protocol/signal_codec.h"
#include "adcs/wheel/protocol/signal_table.h"
#include "vcan_peer.h"

namespace adcs::wheel {
namespace {

constexpr std::int64_t kPeriod_ns = 1'000'000;
constexpr std::int64_t kDeadline_ns = 10'000'000;
constexpr double kMotionSpeedLsb_radps = 0.25;  // WheelMotion Speed resolution

BridgeCoreConfig Config() {
  BridgeCoreConfig c{};
  c.command_period_ns = kPeriod_ns;
  c.watchdog_deadline_ns = kDeadline_ns;
  c.telemetry_timeout_ns = 1'000'000'000;
  c.heartbeat_period_ns = 10 * kPeriod_ns;
  return c;
}

CanSocketOptions BridgeSocket() {
  CanSocketOptions o{};
  o.filters = {can_filter{kWheelMotionMsg.base_id, 0x7E0U}};  // 0x180..0x19F: telemetry
  return o;
}

// Drains whatever candump-independent traffic a cansend put on the bus into the core.
void Settle(BridgeCore& core, CanSocket& socket, std::int64_t now_ns) {
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ReceivedFrame rx{};
  while (socket.ReceiveFor(rx, std::chrono::milliseconds(50)) != ReceiveStatus::kEmpty) {
    core.OnReceive(ReceiveStatus::kFrame, rx, now_ns);
  }
}

TEST(BridgeCoreVcanTest, CandumpSeesCommandsMatchingTheTable) {
  // GIVEN a bridge core on vcan0 and candump -L listening
  CanSocket socket(BridgeSocket());
  BridgeCore core(Config(), WheelProfile{}, 0);
  test::Candump dump(test::TempPath(".log"));
  // WHEN it runs 20 cycles, each with a fresh command of (0.25, -0.5, 1.5) N m
  for (int i = 0; i < 20; ++i) {
    core.OnCommand(ReceivedTorqueCommand{{0.25, -0.5, 1.5}, {}, static_cast<std::uint64_t>(i + 1)},
                   i * kPeriod_ns);
    core.RunCycle(socket, i * kPeriod_ns);
  }
  const auto frames = dump.Finish();
  // THEN candump logged 20 frames per wheel id and 2 heartbeats, each with a valid CRC,
  // counters +1 per id, and the torque raw value = round(T / scale) at the table position
  std::map<canid_t, std::vector<can_frame>> by_id;
  for (const auto& d : frames) by_id[d.frame.can_id].push_back(d.frame);
  const double expected_nm[3] = {0.25, -0.5, 1.0};  // 1.5 limited to the profile's 1 N m
  for (int k = 0; k < kWheelCount; ++k) {
    const auto& list = by_id[kTorqueCommandMsg.base_id + static_cast<canid_t>(k)];
    ASSERT_EQ(list.size(), 20U) << "wheel " << k;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const can_frame& f = list[i];
      EXPECT_EQ(f.len, kTorqueCommandMsg.dlc);
      EXPECT_EQ(f.data[7], FrameCrc(f.can_id, f.data));
      const std::uint64_t word = PayloadWord(std::span<const std::uint8_t, 8>(f.data));
      EXPECT_EQ(ExtractRaw(word, sig::kTorqueCmd), std::llround(expected_nm[k] / sig::kTorqueCmd.scale));
      EXPECT_EQ(ExtractRaw(word, sig::kTorqueFailsafe), 0);
      if (i > 0) {
        EXPECT_EQ(static_cast<std::uint8_t>(f.data[6] - list[i - 1].data[6]), 1) << i;
      }
    }
  }
  EXPECT_EQ(by_id[kBridgeHeartbeatMsg.base_id].size(), 2U);
  EXPECT_EQ(socket.counters().sent, 62U);
}

TEST(BridgeCoreVcanTest, CansendTelemetryIsDecoded) {
  // GIVEN a bridge core WHEN cansend puts wheel 2's presence run of motion frames (counters
  // 3, 4, ...) and a health frame on vcan0
  CanSocket socket(BridgeSocket());
  BridgeCore core(Config(), WheelProfile{}, 0);
  for (int i = 0; i < TelemetryReceiver::kPresenceRun; ++i) {
    ASSERT_EQ(test::CanSend(EncodeWheelMotion(WheelMotion{2, -777.125, 0.5}, static_cast<std::uint8_t>(3 + i))), 0);
  }
  WheelHealth h{};
  h.wheel = 2;
  h.temperature_degc = 44;
  h.current_a = 5.0;
  h.status.torque_limited = true;
  ASSERT_EQ(test::CanSend(EncodeWheelHealth(h, 9)), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  core.RunCycle(socket, 0);
  // THEN the telemetry of wheel 2 holds them, stamped by the kernel
  const WheelReading& w = core.telemetry().wheels[2];
  EXPECT_TRUE(w.fresh);
  EXPECT_NEAR(w.speed_radps, -777.125, kMotionSpeedLsb_radps / 2);
  EXPECT_NEAR(w.torque_nm, 0.5, 1e-4);
  EXPECT_EQ(w.temperature_degc, 44);
  EXPECT_NEAR(w.current_a, 5.0, 1e-3);
  EXPECT_TRUE(w.status.torque_limited);
  EXPECT_GT(w.motion_kernel_stamp_ns, 0);
  EXPECT_EQ(core.telemetry().rejected_total(), 0U);
}

TEST(BridgeCoreVcanTest, EachBadFrameClassIsCountedAndDropped) {
  // GIVEN a bridge core with wheel 0 present, whose last accepted motion counter is 10 at
  // 5 rad/s (the presence run ended there)
  CanSocket socket(BridgeSocket());
  BridgeCore core(Config(), WheelProfile{}, 0);
  for (int c = 11 - TelemetryReceiver::kPresenceRun; c <= 10; ++c) {
    ASSERT_EQ(test::CanSend(EncodeWheelMotion(WheelMotion{0, 5.0, 0.0}, static_cast<std::uint8_t>(c))), 0);
  }
  Settle(core, socket, 0);
  ASSERT_TRUE(core.telemetry().wheels[0].fresh);
  ASSERT_NEAR(core.telemetry().wheels[0].speed_radps, 5.0, 1e-3);
  // WHEN cansend sends one frame of each bad class, all claiming 900 rad/s
  const can_frame good = EncodeWheelMotion(WheelMotion{0, 900.0, 0.0}, 11);
  can_frame unknown = good;
  unknown.can_id = 0x18F;  // inside the filter, not in the table
  can_frame short_frame = good;
  short_frame.len = 5;
  can_frame bad_crc = good;
  bad_crc.data[7] ^= 0x5A;
  can_frame out_of_range = good;
  out_of_range.data[0] = 0xFF;  // speed raw 0x7FFFFF = 8388607 > 2e6 rad/s / 0.25
  out_of_range.data[1] = 0xFF;
  out_of_range.data[2] = 0x7F;
  out_of_range.data[7] = FrameCrc(out_of_range.can_id, out_of_range.data);
  for (const can_frame& f : {unknown, short_frame, bad_crc, out_of_range,
                             EncodeWheelMotion(WheelMotion{0, 900.0, 0.0}, 10),  // repeated
                             EncodeWheelMotion(WheelMotion{0, 900.0, 0.0}, 9)}) {  // stale
    ASSERT_EQ(test::CanSend(f), 0);
  }
  Settle(core, socket, 0);
  // THEN each class is counted once and the telemetry still says 5 rad/s
  const WheelTelemetrySet& t = core.telemetry();
  for (const FrameStatus s : {FrameStatus::kUnknownId, FrameStatus::kWrongLength,
                              FrameStatus::kBadCrc, FrameStatus::kOutOfRange,
                              FrameStatus::kRepeatedCounter, FrameStatus::kStaleCounter}) {
    EXPECT_EQ(t.rejected_count(s), 1U) << ToString(s);
  }
  EXPECT_NEAR(t.wheels[0].speed_radps, 5.0, 1e-3);
  EXPECT_EQ(t.wheels[0].motion_frames, 1U);
}

TEST(BridgeCoreVcanTest, WatchdogZeroesWheelsWithinOneDeadline) {
  // GIVEN a bridge core commanding 0.4 N m, with candump listening
  CanSocket socket(BridgeSocket());
  BridgeCore core(Config(), WheelProfile{}, 0);
  test::Candump dump(test::TempPath(".log"));
  core.OnCommand(ReceivedTorqueCommand{{0.4, 0.4, 0.4}, {}, 1}, 0);
  // WHEN the commands stop after t = 0 and the bridge runs 3 deadlines of cycles, then the
  // commands return at 3 deadlines
  const std::int64_t cycles = 3 * kDeadline_ns / kPeriod_ns;
  for (std::int64_t i = 0; i < cycles; ++i) core.RunCycle(socket, i * kPeriod_ns);
  core.OnCommand(ReceivedTorqueCommand{{0.1, 0.1, 0.1}, {}, 2}, cycles * kPeriod_ns);
  core.RunCycle(socket, cycles * kPeriod_ns);
  const auto frames = dump.Finish();
  // THEN on the bus: 0.4 N m for cycles 0..deadline, zero torque with the failsafe bit from
  // the first cycle past the deadline (within one deadline + one period of the last command),
  // and 0.1 N m after the commands returned
  std::vector<TorqueCommand> wheel0;
  for (const auto& d : frames) {
    if (d.frame.can_id == kTorqueCommandMsg.base_id) {
      const auto c = DecodeCommand(d.frame);
      ASSERT_TRUE(c.ok());
      wheel0.push_back(std::get<TorqueCommand>(c.value));
    }
  }
  ASSERT_EQ(wheel0.size(), static_cast<std::size_t>(cycles + 1));
  const std::size_t first_zero = static_cast<std::size_t>(kDeadline_ns / kPeriod_ns) + 1;
  for (std::size_t i = 0; i < wheel0.size() - 1; ++i) {
    EXPECT_EQ(wheel0[i].failsafe, i >= first_zero) << "cycle " << i;
    EXPECT_NEAR(wheel0[i].torque_cmd_nm, i >= first_zero ? 0.0 : 0.4, 1e-4) << "cycle " << i;
  }
  EXPECT_FALSE(wheel0.back().failsafe);
  EXPECT_NEAR(wheel0.back().torque_cmd_nm, 0.1, 1e-4);
  // AND the heartbeats (every 10 cycles: 0, 10, 20, 30 ms) went running → failsafe → running
  std::vector<BridgeState> states;
  for (const auto& d : frames) {
    if (d.frame.can_id == kBridgeHeartbeatMsg.base_id) {
      states.push_back(std::get<BridgeHeartbeat>(DecodeCommand(d.frame).value).state);
    }
  }
  const std::vector<BridgeState> expected{BridgeState::kRunning, BridgeState::kRunning,
                                          BridgeState::kFailsafe, BridgeState::kRunning};
  EXPECT_EQ(states, expected);
  EXPECT_EQ(core.status().watchdog_trips, 1U);
  EXPECT_EQ(core.status().watchdog_recoveries, 1U);
}

TEST(BridgeCoreVcanTest, BusOffErrorFramesAreCountedAndRecovered) {
  // GIVEN a running bridge core WHEN a controller reports bus-off (error frame via cansend)
  CanSocket socket(BridgeSocket());
  BridgeCore core(Config(), WheelProfile{}, 0);
  ASSERT_EQ(test::Run({"cansend", test::kVcan, "20000040#0000000000000000"}), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  core.RunCycle(socket, 0);
  // THEN the bus state is bus_off and counted
  EXPECT_EQ(core.status().bus_state, BusState::kBusOff);
  EXPECT_EQ(core.status().bus.bus_off, 1U);
  // WHEN the controller restarts (CAN_ERR_RESTARTED) THEN active again, one recovery
  ASSERT_EQ(test::Run({"cansend", test::kVcan, "20000100#0000000000000000"}), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  core.RunCycle(socket, kPeriod_ns);
  EXPECT_EQ(core.status().bus_state, BusState::kActive);
  EXPECT_EQ(core.status().bus.recoveries, 1U);
  EXPECT_EQ(core.status().bus.error_frames, 2U);
}

TEST(BridgeCoreVcanTest, InterfaceDownIsCountedWithoutBlockingAndRecovers) {
  // GIVEN a running bridge core
  CanSocket socket(BridgeSocket());
  BridgeCore core(Config(), WheelProfile{}, 0);
  core.OnCommand(ReceivedTorqueCommand{{0.1, 0.1, 0.1}, {}, 1}, 0);
  core.RunCycle(socket, 0);
  ASSERT_EQ(socket.counters().sent, 4U);
  // WHEN vcan0 goes down for 10 cycles (the closest vcan has to a bus-off)
  ASSERT_EQ(test::Run({"ip", "link", "set", test::kVcan, "down"}), 0);
  for (int i = 1; i <= 10; ++i) core.RunCycle(socket, i * kPeriod_ns);
  // THEN every frame (3 per cycle + the heartbeat at 10 ms) is dropped and counted (never
  // queued, never blocking), state down
  EXPECT_EQ(socket.counters().tx_down, 31U);
  EXPECT_EQ(core.status().bus_state, BusState::kDown);
  EXPECT_EQ(core.status().bus.down, 1U);
  // WHEN it comes back THEN the next cycle sends fresh frames and the bus has recovered
  ASSERT_EQ(test::Run({"ip", "link", "set", test::kVcan, "up"}), 0);
  core.RunCycle(socket, 11 * kPeriod_ns);
  core.RunCycle(socket, 12 * kPeriod_ns);
  EXPECT_EQ(core.status().bus_state, BusState::kActive);
  EXPECT_EQ(core.status().bus.recoveries, 1U);
  EXPECT_GE(socket.counters().sent, 7U);
}

TEST(BridgeCoreVcanTest, FullTransmitQueueDropsStaleFramesAndRecovers) {
  // GIVEN vcan0 behind a token-bucket qdisc that passes ~1 frame per 100 ms and queues 1
  ASSERT_EQ(test::Run({"tc", "qdisc", "add", "dev", test::kVcan, "root", "tbf", "rate", "1kbit",
                       "burst", "16", "limit", "16"}), 0);
  CanSocket socket(BridgeSocket());
  BridgeCore core(Config(), WheelProfile{}, 0);
  core.OnCommand(ReceivedTorqueCommand{{0.2, 0.2, 0.2}, {}, 1}, 0);
  // WHEN the bridge runs 50 cycles
  const std::int64_t start = rt::NowNs();
  for (int i = 0; i < 50; ++i) core.RunCycle(socket, i * kPeriod_ns);
  const std::int64_t elapsed_ns = rt::NowNs() - start;
  ASSERT_EQ(test::Run({"tc", "qdisc", "del", "dev", test::kVcan, "root"}), 0);
  // THEN most frames were refused with ENOBUFS, counted as dropped, and the loop went on
  // (150 command frames + 5 heartbeats attempted; none retried)
  const CanSocketCounters& c = socket.counters();
  EXPECT_GT(c.tx_queue_full, 100U);
  EXPECT_EQ(c.sent + c.tx_queue_full, 155U);
  EXPECT_EQ(core.status().bus.tx_queue_full, c.tx_queue_full);
  EXPECT_LT(elapsed_ns, 10'000'000'000) << "the send path blocked";
  // AND once the qdisc is gone, the next cycle's frames are all sent: its 3 wheel frames (fail
  // safe by now: the command is 50 ms old) and the heartbeat due at 50 ms, none refused
  const CanSocketCounters drained = socket.counters();  // a copy: c refers to the live counters
  EXPECT_TRUE(core.RunCycle(socket, 50 * kPeriod_ns));
  EXPECT_EQ(socket.counters().sent, drained.sent + 4U);
  EXPECT_EQ(socket.counters().tx_queue_full, drained.tx_queue_full);
  EXPECT_EQ(core.status().bus.tx_queue_full, drained.tx_queue_full);
}

}  // namespace
}  // namespace adcs::wheel
