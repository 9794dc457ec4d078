#include "adcs/wheel/core/telemetry_receiver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "adcs/wheel/protocol/codec.h"

namespace adcs::wheel {
namespace {

constexpr double kInertia_kgm2 = 0.7259e-4;
constexpr std::int64_t kTimeout_ns = 50'000'000;
constexpr std::int64_t kFramePeriod_ns = 1'000'000;  // a wheel at 1 kHz
constexpr double kSpeedTol_radps = 1e-3;
constexpr int kRun = TelemetryReceiver::kPresenceRun;

ReceivedFrame Rx(const can_frame& f) { return ReceivedFrame{f, 123}; }

// A wheel's motion stream: consecutive counters from `first`, one frame per kFramePeriod_ns.
class MotionStream {
 public:
  MotionStream(std::uint8_t wheel, std::uint8_t first) : wheel_(wheel), next_(first) {}
  FrameStatus Send(TelemetryReceiver& r, double speed_radps, std::int64_t now_ns, double torque_nm = 0.0) {
    return r.OnFrame(Rx(EncodeWheelMotion(WheelMotion{wheel_, speed_radps, torque_nm}, next_++)), now_ns);
  }
  // Sends `n` frames at `speed_radps` from start_ns; returns the time of the last one.
  std::int64_t SendRun(TelemetryReceiver& r, int n, double speed_radps, std::int64_t start_ns) {
    std::int64_t t = start_ns;
    for (int i = 0; i < n; ++i, t += kFramePeriod_ns) EXPECT_EQ(Send(r, speed_radps, t), FrameStatus::kOk);
    return t - kFramePeriod_ns;
  }
  std::uint8_t next() const { return next_; }

 private:
  std::uint8_t wheel_;
  std::uint8_t next_;
};

TEST(SpeedPlausibilityTest, BoundsSpeedAndItsChangeByTheTorqueLimit) {
  // GIVEN the paper's wheel (1 N m, I_w = 0.7259e-4 kg m²: a_max ≈ 13 776 rad/s²), 5000 rad/s max
  WheelProfile profile{};
  profile.max_speed_radps = 5000.0;
  const SpeedPlausibility p = SpeedPlausibility::FromProfile(profile);
  EXPECT_NEAR(p.max_accel_radps2, 1.0 / kInertia_kgm2, 1e-6);
  // THEN speeds beyond the maximum, and NaN, are implausible
  EXPECT_TRUE(p.Plausible(4999.0));
  EXPECT_FALSE(p.Plausible(-5002.0));
  EXPECT_FALSE(p.Plausible(std::numeric_limits<double>::quiet_NaN()));
  // AND in 10 ms the speed can move by at most 2 · a_max · 10 ms + 1 ≈ 276.5 rad/s
  EXPECT_TRUE(p.Plausible(100.0 + 270.0, 100.0, 10'000'000));
  EXPECT_FALSE(p.Plausible(100.0 + 280.0, 100.0, 10'000'000));
  EXPECT_FALSE(p.Plausible(100.0 - 280.0, 100.0, 10'000'000));
  // AND a time step backwards counts as none
  EXPECT_TRUE(p.Plausible(100.5, 100.0, -5'000'000));
  EXPECT_FALSE(p.Plausible(102.0, 100.0, -5'000'000));
}

TEST(TelemetryReceiverTest, AWheelIsPresentAfterARunOfInSequenceFrames) {
  // GIVEN a receiver WHEN wheel 1 sends kPresenceRun - 1 motion frames in sequence
  TelemetryReceiver r(kInertia_kgm2, kTimeout_ns);
  MotionStream wheel(1, 40);
  wheel.SendRun(r, kRun - 1, 100.0, 0);
  // THEN they passed the frame checks but were held back: not present, no telemetry
  const WheelReading& w = r.telemetry().wheels[1];
  EXPECT_FALSE(w.fresh);
  EXPECT_FALSE(r.last_frame_used());
  EXPECT_EQ(w.motion_frames, 0U);
  EXPECT_EQ(w.speed_radps, 0.0);
  EXPECT_EQ(r.presence(1).held_frames, static_cast<std::uint64_t>(kRun - 1));
  EXPECT_EQ(r.telemetry().rejected_total(), 0U);
  // WHEN the next in-sequence frame arrives THEN the wheel is present with that frame's values
  EXPECT_EQ(wheel.Send(r, 100.25, kRun * kFramePeriod_ns, 0.25), FrameStatus::kOk);
  EXPECT_TRUE(r.last_frame_used());
  EXPECT_TRUE(w.fresh);
  EXPECT_NEAR(w.speed_radps, 100.25, kSpeedTol_radps);
  EXPECT_NEAR(w.momentum_nms, kInertia_kgm2 * 100.25, 1e-9);
  EXPECT_NEAR(w.torque_nm, 0.25, 1e-4);
  EXPECT_EQ(w.motion_kernel_stamp_ns, 123);
  EXPECT_EQ(w.motion_frames, 1U);
  EXPECT_EQ(w.lost_frames, 0U);
  EXPECT_EQ(r.presence(1).presences, 1U);
  EXPECT_FALSE(r.telemetry().wheels[0].fresh);
  // AND from then on every in-sequence frame reaches the telemetry
  EXPECT_EQ(wheel.Send(r, 101.0, (kRun + 1) * kFramePeriod_ns), FrameStatus::kOk);
  EXPECT_TRUE(r.last_frame_used());
  EXPECT_EQ(w.motion_frames, 2U);
}

TEST(TelemetryReceiverTest, AWheelAt1kHzIsPresentWithin5ms) {
  // GIVEN a wheel sending at 1 kHz from t = 0 WHEN its frames arrive
  TelemetryReceiver r(kInertia_kgm2, kTimeout_ns);
  MotionStream wheel(0, 252);  // the run crosses the counter's wrap
  std::int64_t present_at_ns = -1;
  for (std::int64_t t = 0; t <= 20 * kFramePeriod_ns && present_at_ns < 0; t += kFramePeriod_ns) {
    wheel.Send(r, -3000.0, t);
    if (r.telemetry().wheels[0].fresh) present_at_ns = t;
  }
  // THEN it is present 5 ms after its first frame
  EXPECT_EQ(present_at_ns, (kRun - 1) * kFramePeriod_ns);
}

TEST(TelemetryReceiverTest, HealthOfAWheelNotPresentIsHeldBack) {
  // GIVEN a receiver WHEN a health frame of wheel 2 arrives before its motion run
  TelemetryReceiver r(kInertia_kgm2, kTimeout_ns);
  WheelHealth h{};
  h.wheel = 2;
  h.temperature_degc = 31;
  h.status.enabled = true;
  h.status.over_temperature = true;
  EXPECT_EQ(r.OnFrame(Rx(EncodeWheelHealth(h, 0)), 0), FrameStatus::kOk);
  // THEN nothing of it reaches the telemetry
  const WheelReading& w = r.telemetry().wheels[2];
  EXPECT_FALSE(r.last_frame_used());
  EXPECT_TRUE(std::isnan(w.temperature_degc));
  EXPECT_FALSE(w.status.over_temperature);
  EXPECT_EQ(w.health_frames, 0U);
  EXPECT_EQ(r.presence(2).held_frames, 1U);
  // WHEN the wheel becomes present and sends health again THEN it is accepted
  MotionStream(2, 0).SendRun(r, kRun, 5.0, 0);
  h.status.over_temperature = false;
  EXPECT_EQ(r.OnFrame(Rx(EncodeWheelHealth(h, 1)), kRun * kFramePeriod_ns), FrameStatus::kOk);
  EXPECT_TRUE(r.last_frame_used());
  EXPECT_EQ(w.temperature_degc, 31);
  EXPECT_TRUE(w.status.enabled);
  EXPECT_EQ(w.health_frames, 1U);
}

TEST(TelemetryReceiverTest, AFrameOutOfSequenceRestartsTheRun) {
  // GIVEN 3 in-sequence frames (counters 10..12) of wheel 0
  TelemetryReceiver r(kInertia_kgm2, kTimeout_ns);
  MotionStream first(0, 10);
  first.SendRun(r, 3, 7.0, 0);
  // WHEN a frame with counter 20 arrives (a gap: lost frames, or noise)
  MotionStream second(0, 20);
  second.SendRun(r, 1, 7.0, 3 * kFramePeriod_ns);
  // THEN the run restarts from it: not present, one restart
  EXPECT_FALSE(r.telemetry().wheels[0].fresh);
  EXPECT_EQ(r.presence(0).run_restarts, 1U);
  // AND a full run from counter 20 on is needed: kPresenceRun - 2 more are held, then present
  second.SendRun(r, kRun - 2, 7.0, 4 * kFramePeriod_ns);
  EXPECT_FALSE(r.telemetry().wheels[0].fresh);
  second.SendRun(r, 1, 7.0, (kRun + 2) * kFramePeriod_ns);
  EXPECT_TRUE(r.telemetry().wheels[0].fresh);
  EXPECT_EQ(r.presence(0).held_frames, static_cast<std::uint64_t>(3 + kRun - 1));
}

TEST(TelemetryReceiverTest, AFrozenSenderNeverBecomesPresent) {
  // GIVEN a receiver WHEN wheel 1 sends the same frame (counter 9) 100 times
  TelemetryReceiver r(kInertia_kgm2, kTimeout_ns);
  const can_frame frozen = EncodeWheelMotion(WheelMotion{1, 50.0, 0.1}, 9);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(r.OnFrame(Rx(frozen), i * kFramePeriod_ns), FrameStatus::kOk);
  // THEN it is never present, and each repeat restarted the run
  EXPECT_FALSE(r.telemetry().wheels[1].fresh);
  EXPECT_EQ(r.telemetry().wheels[1].motion_frames, 0U);
  EXPECT_EQ(r.presence(1).run_restarts, 99U);
}

TEST(TelemetryReceiverTest, CountsAndDropsEachBadFrameClass) {
  // GIVEN a present wheel 0 whose last accepted motion frame is counter 5 at 10 rad/s
  TelemetryReceiver r(kInertia_kgm2, kTimeout_ns);
  MotionStream(0, 0).SendRun(r, kRun, 10.0, 0);
  ASSERT_TRUE(r.telemetry().wheels[0].fresh);
  // WHEN one frame of each bad class arrives, each claiming a speed of 999 rad/s
  const can_frame good = EncodeWheelMotion(WheelMotion{0, 999.0, 0.0}, 6);
  can_frame unknown = good;
  unknown.can_id = 0x555;
  can_frame short_frame = good;
  short_frame.len = 6;
  can_frame bad_crc = good;
  bad_crc.data[7] ^= 0x01;
  const can_frame repeated = EncodeWheelMotion(WheelMotion{0, 999.0, 0.0}, 5);
  const can_frame stale = EncodeWheelMotion(WheelMotion{0, 999.0, 0.0}, 4);
  can_frame out_of_range = good;
  out_of_range.data[5] = 0x7F;  // torque raw 0x7Fxx > 3 N m
  out_of_range.data[7] = FrameCrc(out_of_range.can_id, out_of_range.data);
  EXPECT_EQ(r.OnFrame(Rx(unknown), 0), FrameStatus::kUnknownId);
  EXPECT_EQ(r.OnFrame(Rx(short_frame), 0), FrameStatus::kWrongLength);
  EXPECT_EQ(r.OnFrame(Rx(bad_crc), 0), FrameStatus::kBadCrc);
  EXPECT_EQ(r.OnFrame(Rx(repeated), 0), FrameStatus::kRepeatedCounter);
  EXPECT_EQ(r.OnFrame(Rx(stale), 0), FrameStatus::kStaleCounter);
  EXPECT_EQ(r.OnFrame(Rx(out_of_range), 0), FrameStatus::kOutOfRange);
  // THEN each class is counted once and none reached the telemetry
  const WheelTelemetrySet& t = r.telemetry();
  for (const FrameStatus s : {FrameStatus::kUnknownId, FrameStatus::kWrongLength,
                              FrameStatus::kBadCrc, FrameStatus::kRepeatedCounter,
                              FrameStatus::kStaleCounter, FrameStatus::kOutOfRange}) {
    EXPECT_EQ(t.rejected_count(s), 1U) << ToString(s);
  }
  EXPECT_EQ(t.rejected_total(), 6U);
  EXPECT_NEAR(t.wheels[0].speed_radps, 10.0, kSpeedTol_radps);
  EXPECT_EQ(t.wheels[0].motion_frames, 1U);
  // AND the good frame is still accepted afterwards
  EXPECT_EQ(r.OnFrame(Rx(good), 0), FrameStatus::kOk);
  EXPECT_TRUE(r.last_frame_used());
}

TEST(TelemetryReceiverTest, SilentWheelTimesOutAndNeedsANewRunAfterRestart) {
  // GIVEN wheel 2 present (counters 200..205) WHEN it is silent for longer than the timeout
  TelemetryReceiver r(kInertia_kgm2, kTimeout_ns);
  const std::int64_t last_ns = MotionStream(2, 200).SendRun(r, kRun, 1.0, 0);
  r.CheckTimeouts(last_ns + kTimeout_ns);
  EXPECT_TRUE(r.telemetry().wheels[2].fresh);
  r.CheckTimeouts(last_ns + kTimeout_ns + 1);
  // THEN not present, one timeout
  EXPECT_FALSE(r.telemetry().wheels[2].fresh);
  EXPECT_EQ(r.telemetry().wheels[2].timeouts, 1U);
  // WHEN the wheel restarts (counter 0): its first frames are held, a full run makes it present
  MotionStream restarted(2, 0);
  const std::int64_t back_ns = last_ns + kTimeout_ns + 2;
  restarted.SendRun(r, kRun - 1, 2.0, back_ns);
  EXPECT_FALSE(r.telemetry().wheels[2].fresh);
  EXPECT_NEAR(r.telemetry().wheels[2].speed_radps, 1.0, kSpeedTol_radps);  // the last known
  restarted.SendRun(r, 1, 2.0, back_ns + kRun * kFramePeriod_ns);
  EXPECT_TRUE(r.telemetry().wheels[2].fresh);
  EXPECT_NEAR(r.telemetry().wheels[2].speed_radps, 2.0, kSpeedTol_radps);
  EXPECT_EQ(r.presence(2).presences, 2U);
  EXPECT_EQ(r.telemetry().rejected_total(), 0U);
}

TEST(TelemetryReceiverTest, AfterATimeoutAnImplausibleSpeedIsDroppedAndCounted) {
  // GIVEN wheel 0 present at 100 rad/s, then silent past the timeout
  TelemetryReceiver r(kInertia_kgm2, kTimeout_ns);
  const std::int64_t last_ns = MotionStream(0, 0).SendRun(r, kRun, 100.0, 0);
  r.CheckTimeouts(last_ns + kTimeout_ns + 1);
  ASSERT_FALSE(r.telemetry().wheels[0].fresh);
  // WHEN 10 ms later a well-formed run claims 100 000 rad/s (the rotor cannot get there: at
  // 2 · 1 N m / I_w it reaches ±1 650 rad/s of 100 in 60 ms)
  const std::int64_t back_ns = last_ns + kTimeout_ns + 10'000'000;
  MotionStream(0, 50).SendRun(r, 2 * kRun, 100'000.0, back_ns);
  // THEN every frame of it is dropped and counted as implausible; the wheel is not present
  EXPECT_FALSE(r.telemetry().wheels[0].fresh);
  EXPECT_EQ(r.presence(0).implausible_speed, static_cast<std::uint64_t>(2 * kRun));
  EXPECT_EQ(r.presence(0).presences, 1U);
  EXPECT_NEAR(r.telemetry().wheels[0].speed_radps, 100.0, kSpeedTol_radps);
  // WHEN the real wheel returns at 150 rad/s (reachable) THEN it is present after one run
  MotionStream(0, 90).SendRun(r, kRun, 150.0, back_ns + 20'000'000);
  EXPECT_TRUE(r.telemetry().wheels[0].fresh);
  EXPECT_NEAR(r.telemetry().wheels[0].speed_radps, 150.0, kSpeedTol_radps);
}

TEST(TelemetryReceiverTest, ASpeedBeyondTheProfileMaximumNeverMakesAWheelPresent) {
  // GIVEN a receiver for a wheel of at most 1000 rad/s WHEN a run at 1500 rad/s arrives
  WheelProfile profile{};
  profile.max_speed_radps = 1000.0;
  TelemetryReceiver r(kInertia_kgm2, kTimeout_ns, SpeedPlausibility::FromProfile(profile));
  MotionStream(1, 0).SendRun(r, 2 * kRun, 1500.0, 0);
  // THEN it is not present and every frame is counted as implausible
  EXPECT_FALSE(r.telemetry().wheels[1].fresh);
  EXPECT_EQ(r.presence(1).implausible_speed, static_cast<std::uint64_t>(2 * kRun));
}

TEST(TelemetryReceiverTest, RandomFramesWithValidCrcNeverMakeAWheelPresent) {
  // GIVEN a receiver WHEN a babbler sends 200 000 frames on 0x180..0x182 with random payloads
  // and counters but a correct CRC (worse than noise, which passes the CRC at 1/256)
  TelemetryReceiver r(kInertia_kgm2, kTimeout_ns);
  std::mt19937 rng(20261214);
  std::uint64_t passed = 0;
  std::uint64_t used = 0;
  for (int i = 0; i < 200'000; ++i) {
    can_frame f{};
    f.can_id = kWheelMotionMsg.base_id + static_cast<canid_t>(rng() % kWheelCount);
    f.len = 8;
    for (int b = 0; b < 7; ++b) f.data[b] = static_cast<std::uint8_t>(rng());
    f.data[7] = FrameCrc(f.can_id, f.data);
    if (r.OnFrame(Rx(f), i * 10'000) == FrameStatus::kOk) ++passed;
    if (r.last_frame_used()) ++used;
  }
  // THEN no wheel became present and nothing reached the telemetry; every frame that passed
  // the frame checks was held back (restarting the run nearly every time)
  std::uint64_t held = 0;
  for (std::size_t k = 0; k < kWheelCount; ++k) {
    EXPECT_FALSE(r.telemetry().wheels[k].fresh) << k;
    EXPECT_EQ(r.telemetry().wheels[k].motion_frames, 0U) << k;
    EXPECT_EQ(r.presence(k).presences, 0U) << k;
    held += r.presence(k).held_frames;
    EXPECT_GT(r.presence(k).run_restarts, r.presence(k).held_frames * 9 / 10) << k;
  }
  EXPECT_EQ(used, 0U);
  EXPECT_GT(passed, 150'000U);  // most are in range
  EXPECT_EQ(held, passed);
}

TEST(TelemetryReceiverTest, CountsLostFrames) {
  // GIVEN a present wheel 0 at counter 5 WHEN counter 8 arrives THEN two frames are lost
  TelemetryReceiver r(kInertia_kgm2, kTimeout_ns);
  MotionStream(0, 0).SendRun(r, kRun, 1.0, 0);
  r.OnFrame(Rx(EncodeWheelMotion(WheelMotion{0, 1.0, 0.0}, 8)), kRun * kFramePeriod_ns);
  EXPECT_EQ(r.telemetry().wheels[0].lost_frames, 2U);
}

}  // namespace
}  // namespace adcs::wheel
