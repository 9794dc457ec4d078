#include "adcs/wheel/protocol/codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "adcs/wheel/protocol/signal_table.h"

namespace adcs::wheel {
namespace {

constexpr double kTorqueLsb_Nm = 1e-4;
constexpr double kSpeedLsb_radps = 1e-3;        // SpeedRef
constexpr double kMotionSpeedLsb_radps = 0.25;  // WheelMotion Speed

TEST(CodecTest, TorqueCommandLayoutMatchesTable) {
  // GIVEN a torque command of 0.5 N m to wheel 1 with counter 42
  const can_frame f = EncodeTorqueCommand(TorqueCommand{1, 0.5, false}, 42);
  // THEN id 0x101, 8 bytes, raw 5000 = 0x1388 little endian, counter in byte 6, CRC in byte 7
  EXPECT_EQ(f.can_id, 0x101U);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(f.data[0], 0x88);
  EXPECT_EQ(f.data[1], 0x13);
  EXPECT_EQ(f.data[2], 0x00);
  EXPECT_EQ(f.data[6], 42);
  EXPECT_EQ(f.data[7], FrameCrc(f.can_id, f.data));
}

TEST(CodecTest, CommandRoundTrips) {
  // GIVEN commands WHEN encoded and decoded THEN values, wheel, counter survive
  const auto t = DecodeCommand(EncodeTorqueCommand(TorqueCommand{2, -0.7321, true}, 9));
  ASSERT_EQ(t.status, FrameStatus::kOk);
  const auto& tc = std::get<TorqueCommand>(t.value);
  EXPECT_EQ(tc.wheel, 2);
  EXPECT_NEAR(tc.torque_cmd_nm, -0.7321, kTorqueLsb_Nm / 2);
  EXPECT_TRUE(tc.failsafe);
  EXPECT_EQ(t.counter, 9);

  const auto s = DecodeCommand(EncodeSpeedCommand(SpeedCommand{0, 1234.5678, false}, 200));
  ASSERT_EQ(s.status, FrameStatus::kOk);
  EXPECT_NEAR(std::get<SpeedCommand>(s.value).speed_ref_radps, 1234.5678, kSpeedLsb_radps / 2);

  const auto h = DecodeCommand(EncodeBridgeHeartbeat(
      BridgeHeartbeat{BridgeState::kFailsafe, 3, 123456789U}, 1));
  ASSERT_EQ(h.status, FrameStatus::kOk);
  EXPECT_EQ(std::get<BridgeHeartbeat>(h.value).state, BridgeState::kFailsafe);
  EXPECT_EQ(std::get<BridgeHeartbeat>(h.value).watchdog_trips, 3);
  EXPECT_EQ(std::get<BridgeHeartbeat>(h.value).uptime_ms, 123456789U);
}

TEST(CodecTest, TelemetryRoundTrips) {
  // GIVEN a motion and a health frame WHEN decoded THEN the values come back
  const auto m = DecodeTelemetry(EncodeWheelMotion(WheelMotion{1, -15000.25, 0.9999}, 77));
  ASSERT_EQ(m.status, FrameStatus::kOk);
  const auto& mv = std::get<WheelMotion>(m.value);
  EXPECT_EQ(mv.wheel, 1);
  EXPECT_NEAR(mv.speed_radps, -15000.25, kMotionSpeedLsb_radps / 2);
  EXPECT_NEAR(mv.torque_nm, 0.9999, kTorqueLsb_Nm / 2);
  EXPECT_EQ(m.counter, 77);

  WheelHealth in{};
  in.wheel = 2;
  in.current_a = -1.25;
  in.temperature_degc = -12;
  in.status.enabled = true;
  in.status.stuck = true;
  in.status.fault = true;
  in.last_cmd_counter = 33;
  in.rx_error_count = 4;
  const auto h = DecodeTelemetry(EncodeWheelHealth(in, 5));
  ASSERT_EQ(h.status, FrameStatus::kOk);
  const auto& hv = std::get<WheelHealth>(h.value);
  EXPECT_EQ(hv.wheel, 2);
  EXPECT_NEAR(hv.current_a, -1.25, 1e-3 / 2);
  EXPECT_EQ(hv.temperature_degc, -12);
  EXPECT_EQ(hv.status, in.status);
  EXPECT_EQ(hv.last_cmd_counter, 33);
  EXPECT_EQ(hv.rx_error_count, 4);
}

TEST(CodecTest, MotionFrameCarriesTheCommandEcho) {
  // GIVEN a motion frame of wheel 0 echoing command frame counter 0x35, applied
  const can_frame f = EncodeWheelMotion(WheelMotion{0, 2.5, 0.0, 0x35, true}, 4);
  // THEN speed raw 10 in bytes 0..2, CmdCounter in bits 24..30 and CmdValid in bit 31
  EXPECT_EQ(f.data[0], 10);
  EXPECT_EQ(f.data[1], 0);
  EXPECT_EQ(f.data[2], 0);
  EXPECT_EQ(f.data[3], 0x35 | 0x80);
  // AND it decodes back
  const auto d = DecodeTelemetry(f);
  ASSERT_TRUE(d.ok()) << ToString(d.status);
  EXPECT_EQ(std::get<WheelMotion>(d.value).cmd_counter, 0x35);
  EXPECT_TRUE(std::get<WheelMotion>(d.value).cmd_valid);
  // WHEN the echoed counter is 200 (8 bits) and not valid THEN its low 7 bits travel, invalid
  const auto e = DecodeTelemetry(EncodeWheelMotion(WheelMotion{1, -2.5, 0.0, 200, false}, 5));
  ASSERT_TRUE(e.ok()) << ToString(e.status);
  EXPECT_EQ(std::get<WheelMotion>(e.value).cmd_counter, 200 % 128);
  EXPECT_FALSE(std::get<WheelMotion>(e.value).cmd_valid);
  EXPECT_EQ(std::get<WheelMotion>(e.value).speed_radps, -2.5);
}

TEST(CodecTest, MotionSpeedKeepsItsWireRangeAtTheCoarserStep) {
  // GIVEN speeds at the wire range and beyond WHEN encoded and decoded
  const auto at = DecodeTelemetry(EncodeWheelMotion(WheelMotion{0, -2.0e6, 0.0}, 0));
  const auto beyond = DecodeTelemetry(EncodeWheelMotion(WheelMotion{0, 5.0e6, 0.0}, 1));
  // THEN -2e6 rad/s survives exactly and 5e6 rad/s is saturated to +2e6
  ASSERT_TRUE(at.ok());
  ASSERT_TRUE(beyond.ok());
  EXPECT_EQ(std::get<WheelMotion>(at.value).speed_radps, -2.0e6);
  EXPECT_NEAR(std::get<WheelMotion>(beyond.value).speed_radps, sig::kSpeed.max, kMotionSpeedLsb_radps);
}

TEST(CodecTest, EncoderSaturatesAndSendsNanAsZero) {
  // GIVEN a command of 10 N m (above the 3 N m wire range) and one of NaN
  const auto big = DecodeCommand(EncodeTorqueCommand(TorqueCommand{0, 10.0, false}, 0));
  const auto nan = DecodeCommand(
      EncodeTorqueCommand(TorqueCommand{0, std::numeric_limits<double>::quiet_NaN(), false}, 0));
  // THEN the first is sent as +3 N m and the second as 0
  EXPECT_NEAR(std::get<TorqueCommand>(big.value).torque_cmd_nm, sig::kTorqueCmd.max, kTorqueLsb_Nm);
  EXPECT_EQ(std::get<TorqueCommand>(nan.value).torque_cmd_nm, 0.0);
}

TEST(CodecTest, RejectsUnknownIdsAndDirections) {
  // GIVEN a frame on an id not in the table, a command given to the telemetry decoder, an
  // extended-id frame and a remote frame
  can_frame unknown = EncodeWheelMotion(WheelMotion{0, 1.0, 0.1}, 0);
  unknown.can_id = 0x7FF;
  const can_frame command = EncodeTorqueCommand(TorqueCommand{0, 0.1, false}, 0);
  can_frame extended = EncodeWheelMotion(WheelMotion{0, 1.0, 0.1}, 0);
  extended.can_id |= CAN_EFF_FLAG;
  can_frame remote = EncodeWheelMotion(WheelMotion{0, 1.0, 0.1}, 0);
  remote.can_id |= CAN_RTR_FLAG;
  // THEN each is kUnknownId for the telemetry decoder
  EXPECT_EQ(DecodeTelemetry(unknown).status, FrameStatus::kUnknownId);
  EXPECT_EQ(DecodeTelemetry(command).status, FrameStatus::kUnknownId);
  EXPECT_EQ(DecodeTelemetry(extended).status, FrameStatus::kUnknownId);
  EXPECT_EQ(DecodeTelemetry(remote).status, FrameStatus::kUnknownId);
  // AND telemetry given to the command decoder is kUnknownId too
  EXPECT_EQ(DecodeCommand(EncodeWheelMotion(WheelMotion{}, 0)).status, FrameStatus::kUnknownId);
}

TEST(CodecTest, RejectsWrongLength) {
  // GIVEN a valid motion frame WHEN its DLC is 7 THEN kWrongLength
  can_frame f = EncodeWheelMotion(WheelMotion{0, 1.0, 0.1}, 0);
  f.len = 7;
  EXPECT_EQ(DecodeTelemetry(f).status, FrameStatus::kWrongLength);
}

TEST(CodecTest, RejectsCorruptedPayloadAndMovedId) {
  // GIVEN a valid motion frame WHEN a payload bit flips, or the same payload arrives on another
  // wheel's id THEN kBadCrc (the CRC covers the id)
  can_frame flipped = EncodeWheelMotion(WheelMotion{0, 1.0, 0.1}, 0);
  flipped.data[2] ^= 0x10;
  EXPECT_EQ(DecodeTelemetry(flipped).status, FrameStatus::kBadCrc);
  can_frame moved = EncodeWheelMotion(WheelMotion{0, 1.0, 0.1}, 0);
  moved.can_id = kWheelMotionMsg.base_id + 1;
  EXPECT_EQ(DecodeTelemetry(moved).status, FrameStatus::kBadCrc);
}

TEST(CodecTest, RejectsOutOfRangeWithValidCrc) {
  // GIVEN a motion frame whose torque raw is 32767 (3.2767 N m > 3 N m), CRC recomputed
  can_frame f = EncodeWheelMotion(WheelMotion{0, 1.0, 0.1}, 0);
  f.data[4] = 0xFF;
  f.data[5] = 0x7F;
  f.data[7] = FrameCrc(f.can_id, f.data);
  // THEN kOutOfRange
  EXPECT_EQ(DecodeTelemetry(f).status, FrameStatus::kOutOfRange);
  // AND a temperature of -100 °C is out of range too
  can_frame cold = EncodeWheelHealth(WheelHealth{}, 0);
  cold.data[2] = static_cast<std::uint8_t>(-100);
  cold.data[7] = FrameCrc(cold.can_id, cold.data);
  EXPECT_EQ(DecodeTelemetry(cold).status, FrameStatus::kOutOfRange);
}

}  // namespace
}  // namespace adcs::wheel
