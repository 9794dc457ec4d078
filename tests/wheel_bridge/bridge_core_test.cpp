#include "adcs/wheel/core/bridge_core.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "adcs/wheel/protocol/codec.h"

namespace adcs::wheel {
namespace {

constexpr std::int64_t kPeriod_ns = 1'000'000;
constexpr std::int64_t kDeadline_ns = 20'000'000;
constexpr double kTorqueTol_Nm = 1e-4;
constexpr double kSpeedTol_radps = 2e-3;

BridgeCoreConfig Config() {
  BridgeCoreConfig c{};
  c.command_period_ns = kPeriod_ns;
  c.watchdog_deadline_ns = kDeadline_ns;
  c.telemetry_timeout_ns = kDeadline_ns;
  c.heartbeat_period_ns = 100 * kPeriod_ns;
  return c;
}

ReceivedTorqueCommand Cmd(std::uint64_t seq, double t0, double t1, double t2) {
  return ReceivedTorqueCommand{{t0, t1, t2}, {}, seq};
}

TorqueCommand DecodeTorque(const can_frame& f) {
  const auto d = DecodeCommand(f);
  EXPECT_TRUE(d.ok()) << ToString(d.status);
  return std::get<TorqueCommand>(d.value);
}

SpeedCommand DecodeSpeed(const can_frame& f) {
  const auto d = DecodeCommand(f);
  EXPECT_TRUE(d.ok()) << ToString(d.status);
  return std::get<SpeedCommand>(d.value);
}

WheelProfile SpeedProfile() {
  WheelProfile profile{};
  profile.mode = WheelMode::kSpeed;
  return profile;
}

// A wheel's motion frames into the core: consecutive counters, one per call.
class Wheel {
 public:
  explicit Wheel(std::uint8_t k, std::uint8_t first_counter = 0) : k_(k), next_(first_counter) {}
  void Send(BridgeCore& core, double speed_radps, std::int64_t now_ns) {
    const ReceivedFrame rx{EncodeWheelMotion(WheelMotion{k_, speed_radps, 0.0}, next_++), 0};
    core.OnReceive(ReceiveStatus::kFrame, rx, now_ns);
  }
  // The run that makes the wheel present (TelemetryReceiver::kPresenceRun frames).
  void MakePresent(BridgeCore& core, double speed_radps, std::int64_t now_ns) {
    for (int i = 0; i < TelemetryReceiver::kPresenceRun; ++i) Send(core, speed_radps, now_ns);
    EXPECT_TRUE(core.telemetry().wheels[k_].fresh);
  }

 private:
  std::uint8_t k_;
  std::uint8_t next_;
};

TEST(BridgeCoreTest, ZeroTorqueUntilFirstCommandThenLimited) {
  // GIVEN a torque-mode bridge WHEN no command arrived THEN failsafe zero frames + heartbeat
  BridgeCore core(Config(), WheelProfile{}, 0);
  CycleFrames f = core.Cycle(0);
  ASSERT_EQ(f.count, 4);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(DecodeTorque(f.frames[static_cast<std::size_t>(k)]).torque_cmd_nm, 0.0);
    EXPECT_TRUE(DecodeTorque(f.frames[static_cast<std::size_t>(k)]).failsafe);
  }
  const auto hb = DecodeCommand(f.frames[3]);
  ASSERT_TRUE(hb.ok());
  EXPECT_EQ(std::get<BridgeHeartbeat>(hb.value).state, BridgeState::kFailsafe);
  // WHEN a command of (0.5, -2, 0.1) N m arrives THEN it is sent, -2 limited to -1 N m
  EXPECT_EQ(core.OnCommand(Cmd(1, 0.5, -2.0, 0.1), kPeriod_ns), CommandVerdict::kAccepted);
  f = core.Cycle(kPeriod_ns);
  ASSERT_EQ(f.count, 3);
  EXPECT_NEAR(DecodeTorque(f.frames[0]).torque_cmd_nm, 0.5, kTorqueTol_Nm);
  EXPECT_NEAR(DecodeTorque(f.frames[1]).torque_cmd_nm, -1.0, kTorqueTol_Nm);
  EXPECT_NEAR(DecodeTorque(f.frames[2]).torque_cmd_nm, 0.1, kTorqueTol_Nm);
  EXPECT_FALSE(DecodeTorque(f.frames[0]).failsafe);
  EXPECT_FALSE(core.status().failsafe);
  EXPECT_TRUE(core.encoder().limited()[1]);
}

TEST(BridgeCoreTest, ANewCommandGoesOutOnArrivalAndOncePerPeriod) {
  // GIVEN a bridge past its first cycle, with no command yet: nothing to send early
  BridgeCore core(Config(), WheelProfile{}, 0);
  core.Cycle(0);
  EXPECT_EQ(core.CommandFrames(kPeriod_ns / 4).count, 0);
  // WHEN a command arrives between cycles THEN its frames go out at once,
  core.OnCommand(Cmd(1, 0.2, 0.0, -0.2), kPeriod_ns / 2);
  CycleFrames f = core.CommandFrames(kPeriod_ns / 2);
  ASSERT_EQ(f.count, 3);
  EXPECT_EQ(f.wheel_frames, 3);
  EXPECT_NEAR(DecodeTorque(f.frames[0]).torque_cmd_nm, 0.2, kTorqueTol_Nm);
  // a second command in the same period waits (one frame per wheel per period),
  core.OnCommand(Cmd(2, 0.4, 0.0, -0.4), 3 * kPeriod_ns / 4);
  EXPECT_EQ(core.CommandFrames(3 * kPeriod_ns / 4).count, 0);
  // the period's cycle sends no wheel frame again,
  f = core.Cycle(kPeriod_ns);
  EXPECT_EQ(f.wheel_frames, 0);
  EXPECT_EQ(f.count, 0);
  // and the next period carries the waiting command.
  f = core.CommandFrames(kPeriod_ns + kPeriod_ns / 10);
  ASSERT_EQ(f.wheel_frames, 3);
  EXPECT_NEAR(DecodeTorque(f.frames[0]).torque_cmd_nm, 0.4, kTorqueTol_Nm);
  EXPECT_EQ(core.status().early_sends, 2U);
  // WHEN no command comes in a period THEN the cycle holds the last one.
  core.Cycle(2 * kPeriod_ns);
  f = core.Cycle(3 * kPeriod_ns);
  ASSERT_EQ(f.wheel_frames, 3);
  EXPECT_NEAR(DecodeTorque(f.frames[2]).torque_cmd_nm, -0.4, kTorqueTol_Nm);
}

TEST(BridgeCoreTest, WatchdogZeroesWithinOneDeadlineAndRecovers) {
  // GIVEN a valid command at t = 0
  BridgeCore core(Config(), WheelProfile{}, 0);
  core.OnCommand(Cmd(1, 0.3, 0.3, 0.3), 0);
  // WHEN no further command arrives THEN frames carry 0.3 N m up to the deadline and zero
  // with the failsafe bit from the first cycle after it
  std::int64_t first_zero_ns = -1;
  for (std::int64_t t = 0; t <= 2 * kDeadline_ns; t += kPeriod_ns) {
    const CycleFrames f = core.Cycle(t);
    const TorqueCommand c = DecodeTorque(f.frames[0]);
    if (c.failsafe && first_zero_ns < 0) first_zero_ns = t;
    if (first_zero_ns < 0) {
      EXPECT_NEAR(c.torque_cmd_nm, 0.3, kTorqueTol_Nm) << t;
    } else {
      EXPECT_EQ(c.torque_cmd_nm, 0.0) << t;
    }
  }
  EXPECT_GT(first_zero_ns, kDeadline_ns - kPeriod_ns);
  EXPECT_LE(first_zero_ns, kDeadline_ns + kPeriod_ns);
  EXPECT_EQ(core.status().watchdog_trips, 1U);
  // WHEN commands return THEN normal frames again and one recovery
  core.OnCommand(Cmd(2, -0.2, 0, 0), 3 * kDeadline_ns);
  EXPECT_NEAR(DecodeTorque(core.Cycle(3 * kDeadline_ns).frames[0]).torque_cmd_nm, -0.2,
              kTorqueTol_Nm);
  EXPECT_EQ(core.status().watchdog_recoveries, 1U);
}

TEST(BridgeCoreTest, RejectsNonFiniteAndOldCommands) {
  // GIVEN an accepted command seq 5 WHEN NaN, then seq 5 again, then seq 3 arrive
  BridgeCore core(Config(), WheelProfile{}, 0);
  ASSERT_EQ(core.OnCommand(Cmd(5, 0.1, 0.1, 0.1), 0), CommandVerdict::kAccepted);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(core.OnCommand(Cmd(6, nan, 0, 0), 0), CommandVerdict::kNotFinite);
  EXPECT_EQ(core.OnCommand(Cmd(7, 0, std::numeric_limits<double>::infinity(), 0), 0),
            CommandVerdict::kNotFinite);
  EXPECT_EQ(core.OnCommand(Cmd(5, 0.9, 0.9, 0.9), 0), CommandVerdict::kNotNewer);
  EXPECT_EQ(core.OnCommand(Cmd(3, 0.9, 0.9, 0.9), 0), CommandVerdict::kNotNewer);
  // THEN they are counted, do not feed the watchdog, and the last valid torque is sent
  EXPECT_EQ(core.status().commands_not_finite, 2U);
  EXPECT_EQ(core.status().commands_not_newer, 2U);
  EXPECT_NEAR(DecodeTorque(core.Cycle(kPeriod_ns).frames[0]).torque_cmd_nm, 0.1, kTorqueTol_Nm);
  // AND the watchdog expires after the deadline of the last VALID command (t = 0)
  core.OnCommand(Cmd(2, 0.5, 0.5, 0.5), kDeadline_ns);  // old seq: refused
  EXPECT_TRUE(DecodeTorque(core.Cycle(kDeadline_ns + kPeriod_ns).frames[0]).failsafe);
}

TEST(BridgeCoreTest, SpeedModeStepsReferenceByTorqueDtOverInertia) {
  // GIVEN a speed-mode profile and a present wheel 0 measured at 50 rad/s
  const WheelProfile profile = SpeedProfile();
  BridgeCore core(Config(), profile, 0);
  Wheel(0).MakePresent(core, 50.0, 0);
  // WHEN 0.5 N m is commanded for 10 cycles of 1 ms
  core.OnCommand(Cmd(1, 0.5, 0.0, 0.0), 0);
  SpeedCommand last{};
  for (int i = 1; i <= 10; ++i) {
    last = std::get<SpeedCommand>(DecodeCommand(core.Cycle(i * kPeriod_ns).frames[0]).value);
  }
  // THEN the reference is 50 + 10 · 0.5 · 1e-3 / I_w rad/s; wheel 1 (no telemetry) is held
  const double expected = 50.0 + 10 * 0.5 * 1e-3 / profile.rotor_inertia_kgm2;
  EXPECT_NEAR(last.speed_ref_radps, expected, kSpeedTol_radps);
  EXPECT_FALSE(last.failsafe);
  const auto held = std::get<SpeedCommand>(DecodeCommand(core.Cycle(11 * kPeriod_ns).frames[1]).value);
  EXPECT_TRUE(held.failsafe);
}

TEST(BridgeCoreTest, SpeedModeHoldsAWheelUntilItIsPresent) {
  // GIVEN a speed-mode bridge with valid commands arriving every cycle
  BridgeCore core(Config(), SpeedProfile(), 0);
  Wheel wheel(0, 77);
  // WHEN wheel 0 sends one frame fewer than the presence run, one per cycle
  for (int i = 0; i < TelemetryReceiver::kPresenceRun - 1; ++i) {
    const std::int64_t t = i * kPeriod_ns;
    wheel.Send(core, 1234.0, t);
    core.OnCommand(Cmd(static_cast<std::uint64_t>(i + 1), 0.5, 0.5, 0.5), t);
    const SpeedCommand c = DecodeSpeed(core.Cycle(t).frames[0]);
    // THEN every frame holds (Failsafe 1) at the initial reference, never the measured speed
    EXPECT_TRUE(c.failsafe) << i;
    EXPECT_EQ(c.speed_ref_radps, 0.0) << i;
    EXPECT_FALSE(core.telemetry().wheels[0].fresh) << i;
  }
  EXPECT_EQ(core.status().frames_held, static_cast<std::uint64_t>(TelemetryReceiver::kPresenceRun - 1));
  EXPECT_EQ(core.status().wheel_presences, 0U);
  // WHEN the run completes THEN the reference is seeded from the measured speed and stepped
  const std::int64_t t = TelemetryReceiver::kPresenceRun * kPeriod_ns;
  wheel.Send(core, 1234.0, t);
  core.OnCommand(Cmd(100, 0.5, 0.5, 0.5), t);
  const SpeedCommand c = DecodeSpeed(core.Cycle(t).frames[0]);
  EXPECT_FALSE(c.failsafe);
  EXPECT_NEAR(c.speed_ref_radps, 1234.0 + 0.5 * 1e-3 / SpeedProfile().rotor_inertia_kgm2, kSpeedTol_radps);
  EXPECT_EQ(core.status().wheel_presences, 1U);
  EXPECT_EQ(core.status().seeds_rejected, 0U);
}

TEST(BridgeCoreTest, SpeedModeSeedsOnlyFromAPresentWheel) {
  // GIVEN a speed-mode bridge commanding 0.2 N m to a present wheel 0 seeded at 50 rad/s
  BridgeCore core(Config(), SpeedProfile(), 0);
  Wheel wheel(0);
  wheel.MakePresent(core, 50.0, 0);
  const double step_radps = 0.2 * 1e-3 / SpeedProfile().rotor_inertia_kgm2;
  std::uint64_t seq = 1;
  core.OnCommand(Cmd(seq++, 0.2, 0.0, 0.0), 0);
  SpeedCommand c = DecodeSpeed(core.Cycle(0).frames[0]);
  ASSERT_FALSE(c.failsafe);
  // WHEN the wheel falls silent past the telemetry timeout while commands keep coming
  std::int64_t t = kPeriod_ns;
  for (; t <= kDeadline_ns + 2 * kPeriod_ns; t += kPeriod_ns) {
    core.OnCommand(Cmd(seq++, 0.2, 0.0, 0.0), t);
    const double before_radps = c.speed_ref_radps;
    c = DecodeSpeed(core.Cycle(t).frames[0]);
    // THEN the seeded reference goes on by the commanded steps only (as torque frames go on)
    EXPECT_FALSE(c.failsafe) << t;
    EXPECT_NEAR(c.speed_ref_radps - before_radps, step_radps, kSpeedTol_radps) << t;
  }
  EXPECT_FALSE(core.telemetry().wheels[0].fresh);
  // WHEN the commands stop until the watchdog trips, then return while the wheel is still silent
  for (; t <= 2 * kDeadline_ns + 6 * kPeriod_ns; t += kPeriod_ns) c = DecodeSpeed(core.Cycle(t).frames[0]);
  EXPECT_TRUE(c.failsafe);
  core.OnCommand(Cmd(seq++, 0.2, 0.0, 0.0), t);
  c = DecodeSpeed(core.Cycle(t).frames[0]);
  // THEN the wheel is held: there is no present wheel to seed from
  EXPECT_TRUE(c.failsafe);
  EXPECT_FALSE(core.encoder().seeded(0));
  // WHEN the wheel returns at 60 rad/s THEN held until its run completes, then seeded from it
  t += kPeriod_ns;
  for (int i = 0; i < TelemetryReceiver::kPresenceRun - 1; ++i) wheel.Send(core, 60.0, t);
  core.OnCommand(Cmd(seq++, 0.2, 0.0, 0.0), t);
  EXPECT_TRUE(DecodeSpeed(core.Cycle(t).frames[0]).failsafe);
  t += kPeriod_ns;
  wheel.Send(core, 60.0, t);
  core.OnCommand(Cmd(seq++, 0.2, 0.0, 0.0), t);
  c = DecodeSpeed(core.Cycle(t).frames[0]);
  EXPECT_FALSE(c.failsafe);
  EXPECT_NEAR(c.speed_ref_radps, 60.0 + step_radps, kSpeedTol_radps);
  EXPECT_EQ(core.status().wheel_presences, 2U);
}

TEST(BridgeCoreTest, AnImplausibleSeedIsRejectedCountedAndNeverUsed) {
  // GIVEN a speed-mode bridge in fail safe (no command yet) that saw wheel 0 present at 50 rad/s
  BridgeCore core(Config(), SpeedProfile(), 0);
  Wheel wheel(0);
  wheel.MakePresent(core, 50.0, 0);
  core.Cycle(0);
  // WHEN, 1 ms later, the wheel's stream claims 100 000 rad/s (in sequence, so it passes the
  // counter check) and a command arrives
  wheel.Send(core, 100'000.0, kPeriod_ns);
  core.OnCommand(Cmd(1, 0.1, 0.1, 0.1), kPeriod_ns);
  const SpeedCommand c = DecodeSpeed(core.Cycle(kPeriod_ns).frames[0]);
  // THEN the seed is rejected and counted, and the wheel stays held at the initial reference
  EXPECT_TRUE(c.failsafe);
  EXPECT_EQ(c.speed_ref_radps, 0.0);
  EXPECT_EQ(core.status().seeds_rejected, 1U);
  EXPECT_EQ(core.encoder().seeds_rejected()[0], 1U);
  EXPECT_FALSE(core.encoder().seeded(0));
  // WHEN the stream reports a reachable speed again THEN it seeds from that one
  wheel.Send(core, 51.0, 2 * kPeriod_ns);
  core.OnCommand(Cmd(2, 0.1, 0.1, 0.1), 2 * kPeriod_ns);
  const SpeedCommand after = DecodeSpeed(core.Cycle(2 * kPeriod_ns).frames[0]);
  EXPECT_FALSE(after.failsafe);
  EXPECT_NEAR(after.speed_ref_radps, 51.0 + 0.1 * 1e-3 / SpeedProfile().rotor_inertia_kgm2, kSpeedTol_radps);
  EXPECT_EQ(core.status().seeds_rejected, 1U);
}

TEST(BridgeCoreTest, ASeedBeyondTheProfileMaximumIsRejected) {
  // GIVEN a speed wheel of at most 1000 rad/s, present at 990 rad/s, first seen now
  WheelProfile profile = SpeedProfile();
  profile.max_speed_radps = 1000.0;
  BridgeCore core(Config(), profile, 0);
  Wheel wheel(1);
  wheel.MakePresent(core, 990.0, 0);
  // WHEN its stream then says 1500 rad/s and a command arrives
  wheel.Send(core, 1500.0, 0);
  core.OnCommand(Cmd(1, 0.0, 0.0, 0.0), 0);
  // THEN the seed is rejected (counted) and the wheel held
  EXPECT_TRUE(DecodeSpeed(core.Cycle(0).frames[1]).failsafe);
  EXPECT_EQ(core.encoder().seeds_rejected()[1], 1U);
}

TEST(BridgeCoreTest, TelemetryOfAWheelNotPresentIsHeldAndCounted) {
  // GIVEN a torque-mode bridge WHEN two unrelated frames (as noise that passed the CRC) arrive
  // for wheel 2, each claiming a torque
  BridgeCore core(Config(), WheelProfile{}, 0);
  for (const std::uint8_t counter : {std::uint8_t{17}, std::uint8_t{200}}) {
    const ReceivedFrame rx{EncodeWheelMotion(WheelMotion{2, -1'932'950.5, 2.5}, counter), 0};
    core.OnReceive(ReceiveStatus::kFrame, rx, 0);
  }
  // THEN the wheel is not present (the sample will say TIMEOUT), its reading is untouched,
  // and the frames are counted as held, one run restart
  const WheelReading& w = core.telemetry().wheels[2];
  EXPECT_FALSE(w.fresh);
  EXPECT_EQ(w.torque_nm, 0.0);
  EXPECT_EQ(w.speed_radps, 0.0);
  EXPECT_EQ(core.status().frames_held, 2U);
  EXPECT_EQ(core.status().presence_run_restarts, 1U);
  EXPECT_EQ(core.presence(2).held_frames, 2U);
  EXPECT_EQ(core.applied(2).first_tx_mono_ns, 0);
}

TEST(BridgeCoreTest, CountersRollPerId) {
  // GIVEN consecutive cycles THEN each wheel's command counter increments by one
  BridgeCore core(Config(), WheelProfile{}, 0);
  const auto a = DecodeCommand(core.Cycle(0).frames[2]);
  const auto b = DecodeCommand(core.Cycle(kPeriod_ns).frames[2]);
  EXPECT_EQ(static_cast<std::uint8_t>(b.counter - a.counter), 1);
}

}  // namespace
}  // namespace adcs::wheel
