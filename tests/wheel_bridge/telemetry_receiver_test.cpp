#include "adcs/wheel/core/telemetry_receiver.h"

#include <gtest/gtest.h>

#include "adcs/wheel/protocol/codec.h"

namespace adcs::wheel {
namespace {

constexpr double kInertia_kgm2 = 0.7259e-4;
constexpr std::int64_t kTimeout_ns = 50'000'000;
constexpr double kSpeedTol_RadS = 1e-3;

ReceivedFrame Rx(const can_frame& f) { return ReceivedFrame{f, 123}; }

TEST(TelemetryReceiverTest, AcceptsMotionAndHealth) {
  // GIVEN a receiver WHEN wheel 1 sends motion and health frames
  TelemetryReceiver r(kInertia_kgm2, kTimeout_ns);
  EXPECT_EQ(r.OnFrame(Rx(EncodeWheelMotion(WheelMotion{1, 100.0, 0.25}, 0)), 0), FrameStatus::kOk);
  WheelHealth h{};
  h.wheel = 1;
  h.temperature_degc = 31;
  h.status.enabled = true;
  EXPECT_EQ(r.OnFrame(Rx(EncodeWheelHealth(h, 0)), 0), FrameStatus::kOk);
  // THEN wheel 1 has speed, momentum I_w ω, torque, temperature, status, and is fresh
  const WheelReading& w = r.telemetry().wheels[1];
  EXPECT_NEAR(w.speed_rad_s, 100.0, kSpeedTol_RadS);
  EXPECT_NEAR(w.momentum_nms, kInertia_kgm2 * 100.0, 1e-9);
  EXPECT_NEAR(w.torque_nm, 0.25, 1e-4);
  EXPECT_EQ(w.temperature_degc, 31);
  EXPECT_TRUE(w.status.enabled);
  EXPECT_TRUE(w.fresh);
  EXPECT_EQ(w.motion_kernel_stamp_ns, 123);
  EXPECT_FALSE(r.telemetry().wheels[0].fresh);
}

TEST(TelemetryReceiverTest, CountsAndDropsEachBadFrameClass) {
  // GIVEN a receiver that accepted motion frame counter 5 of wheel 0 with speed 10 rad/s
  TelemetryReceiver r(kInertia_kgm2, kTimeout_ns);
  ASSERT_EQ(r.OnFrame(Rx(EncodeWheelMotion(WheelMotion{0, 10.0, 0.0}, 5)), 0), FrameStatus::kOk);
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
  EXPECT_NEAR(t.wheels[0].speed_rad_s, 10.0, kSpeedTol_RadS);
  EXPECT_EQ(t.wheels[0].motion_frames, 1U);
  // AND the good frame is still accepted afterwards
  EXPECT_EQ(r.OnFrame(Rx(good), 0), FrameStatus::kOk);
}

TEST(TelemetryReceiverTest, SilentWheelTimesOutAndIsAcceptedAfterRestart) {
  // GIVEN wheel 2 at counter 200 WHEN it is silent for longer than the timeout
  TelemetryReceiver r(kInertia_kgm2, kTimeout_ns);
  ASSERT_EQ(r.OnFrame(Rx(EncodeWheelMotion(WheelMotion{2, 1.0, 0.0}, 200)), 0), FrameStatus::kOk);
  r.CheckTimeouts(kTimeout_ns);
  EXPECT_TRUE(r.telemetry().wheels[2].fresh);
  r.CheckTimeouts(kTimeout_ns + 1);
  // THEN not fresh, one timeout; and a restarted wheel (counter 0) is accepted at once
  EXPECT_FALSE(r.telemetry().wheels[2].fresh);
  EXPECT_EQ(r.telemetry().wheels[2].timeouts, 1U);
  EXPECT_EQ(r.OnFrame(Rx(EncodeWheelMotion(WheelMotion{2, 2.0, 0.0}, 0)), kTimeout_ns + 2),
            FrameStatus::kOk);
  EXPECT_TRUE(r.telemetry().wheels[2].fresh);
}

TEST(TelemetryReceiverTest, CountsLostFrames) {
  // GIVEN counters 0 then 3 on wheel 0 THEN two frames are lost
  TelemetryReceiver r(kInertia_kgm2, kTimeout_ns);
  r.OnFrame(Rx(EncodeWheelMotion(WheelMotion{0, 1.0, 0.0}, 0)), 0);
  r.OnFrame(Rx(EncodeWheelMotion(WheelMotion{0, 1.0, 0.0}, 3)), 0);
  EXPECT_EQ(r.telemetry().wheels[0].lost_frames, 2U);
}

}  // namespace
}  // namespace adcs::wheel
