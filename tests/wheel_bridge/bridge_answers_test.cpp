// Which command the bridge's telemetry answers: the wheels' command echo mapped back to the
// command each frame carried (BridgeCore::applied / answers), without a bus.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <iterator>

#include "adcs/wheel/core/bridge_core.h"
#include "adcs/wheel/protocol/codec.h"

namespace adcs::wheel {
namespace {

constexpr std::int64_t kPeriod_ns = 1'000'000;

BridgeCoreConfig Config() {
  BridgeCoreConfig c{};
  c.command_period_ns = kPeriod_ns;
  c.watchdog_deadline_ns = 20 * kPeriod_ns;
  c.telemetry_timeout_ns = 20 * kPeriod_ns;
  c.heartbeat_period_ns = 100 * kPeriod_ns;
  return c;
}

// A controller command with its own stamp (seq, mono, real); `order` is the bridge's ordering.
ReceivedTorqueCommand Command(std::uint64_t order, std::uint64_t seq, std::int64_t mono_ns) {
  return ReceivedTorqueCommand{{0.1, 0.2, 0.3}, {seq, mono_ns, mono_ns + 7}, order};
}

// Runs one cycle at now_ns whose frames are written at tx_ns; returns each wheel's counter.
std::array<std::uint8_t, kWheelCount> CycleWritten(BridgeCore& core, std::int64_t now_ns,
                                                   std::int64_t tx_ns) {
  const CycleFrames f = core.Cycle(now_ns);
  core.OnFramesWritten(tx_ns);
  std::array<std::uint8_t, kWheelCount> counters{};
  for (std::size_t k = 0; k < counters.size(); ++k) counters[k] = DecodeCommand(f.frames[k]).counter;
  return counters;
}

// The wheels' side: motion frames with consecutive counters per wheel and a command echo. A
// wheel's first frames are the run that makes it present (TelemetryReceiver::kPresenceRun);
// the bridge holds back all but the run's last, so a wheel's first Echo sends the rest first.
class Wheels {
 public:
  void Echo(BridgeCore& core, std::size_t k, std::uint8_t echo, bool valid, std::int64_t now_ns) {
    const auto wheel = static_cast<std::uint8_t>(k);
    for (; sent_[k] < TelemetryReceiver::kPresenceRun - 1; ++sent_[k]) {
      const ReceivedFrame held{EncodeWheelMotion(WheelMotion{wheel, 1.0, 0.0, 0, false}, next_[k]++), 0};
      core.OnReceive(ReceiveStatus::kFrame, held, now_ns);
    }
    ++sent_[k];
    const ReceivedFrame rx{EncodeWheelMotion(WheelMotion{wheel, 1.0, 0.0, echo, valid}, next_[k]++), 0};
    core.OnReceive(ReceiveStatus::kFrame, rx, now_ns);
  }
  void EchoAll(BridgeCore& core, const std::array<std::uint8_t, kWheelCount>& echo, std::int64_t now_ns) {
    for (std::size_t k = 0; k < echo.size(); ++k) Echo(core, k, echo[k], true, now_ns);
  }

 private:
  std::array<std::uint8_t, kWheelCount> next_{};
  std::array<int, kWheelCount> sent_{};
};

TEST(BridgeAnswersTest, TelemetryAnswersTheCommandWhoseFrameTheWheelsEcho) {
  // GIVEN command seq 11 (stamped 1000 ns) accepted and its frames first written at 5000 ns
  BridgeCore core(Config(), WheelProfile{}, 0);
  Wheels wheels;
  ASSERT_EQ(core.OnCommand(Command(1, 11, 1000), 0), CommandVerdict::kAccepted);
  const auto first = CycleWritten(core, 0, 5000);
  // WHEN the three wheels echo those frames
  wheels.EchoAll(core, first, 0);
  // THEN the telemetry answers command 11 with its stamp and first write time
  const FrameOrigin a = core.answers();
  EXPECT_EQ(a.command.seq, 11U);
  EXPECT_EQ(a.command.mono_ns, 1000);
  EXPECT_EQ(a.command.real_ns, 1007);
  EXPECT_EQ(a.first_tx_mono_ns, 5000);
  // WHEN the same command is sent again next cycle and echoed THEN the first write time stays
  const auto repeat = CycleWritten(core, kPeriod_ns, 9000);
  wheels.EchoAll(core, repeat, kPeriod_ns);
  EXPECT_EQ(core.answers().command.seq, 11U);
  EXPECT_EQ(core.answers().first_tx_mono_ns, 5000);
}

TEST(BridgeAnswersTest, ALaggingWheelMakesTheSampleAnswerTheOlderCommand) {
  // GIVEN command 11 applied by all wheels, then command 12 written at 7000 ns
  BridgeCore core(Config(), WheelProfile{}, 0);
  Wheels wheels;
  core.OnCommand(Command(1, 11, 1000), 0);
  const auto first = CycleWritten(core, 0, 5000);
  wheels.EchoAll(core, first, 0);
  core.OnCommand(Command(2, 12, 3000), kPeriod_ns);
  const auto second = CycleWritten(core, kPeriod_ns, 7000);
  // WHEN wheels 0 and 1 echo command 12's frames and wheel 2 still echoes command 11's
  wheels.Echo(core, 0, second[0], true, kPeriod_ns);
  wheels.Echo(core, 1, second[1], true, kPeriod_ns);
  wheels.Echo(core, 2, first[2], true, kPeriod_ns);
  // THEN wheel 0 applies 12, wheel 2 applies 11, and the sample answers the older, 11
  EXPECT_EQ(core.applied(0).command.seq, 12U);
  EXPECT_EQ(core.applied(0).first_tx_mono_ns, 7000);
  EXPECT_EQ(core.applied(2).command.seq, 11U);
  EXPECT_EQ(core.answers().command.seq, 11U);
  // WHEN wheel 2 catches up THEN the sample answers 12
  wheels.Echo(core, 2, second[2], true, 2 * kPeriod_ns);
  EXPECT_EQ(core.answers().command.seq, 12U);
  EXPECT_EQ(core.answers().first_tx_mono_ns, 7000);
}

TEST(BridgeAnswersTest, ACommandOvertakenBeforeItsFramesIsNeverAnswered) {
  // GIVEN commands 11 and 12 both accepted before the next cycle
  BridgeCore core(Config(), WheelProfile{}, 0);
  Wheels wheels;
  core.OnCommand(Command(1, 11, 1000), 0);
  core.OnCommand(Command(2, 12, 2000), 0);
  // WHEN the cycle's frames are echoed THEN they carried 12 only
  wheels.EchoAll(core, CycleWritten(core, 0, 5000), 0);
  EXPECT_EQ(core.answers().command.seq, 12U);
  EXPECT_EQ(core.answers().first_tx_mono_ns, 5000);
}

TEST(BridgeAnswersTest, FailsafeFramesAndHoldingWheelsAnswerNothing) {
  // GIVEN no command yet: the first cycle sends fail-safe frames
  BridgeCore core(Config(), WheelProfile{}, 0);
  Wheels wheels;
  const auto failsafe = CycleWritten(core, 0, 5000);
  // WHEN the wheels echo (and apply) those frames THEN the telemetry answers nothing
  wheels.EchoAll(core, failsafe, 0);
  EXPECT_EQ(core.answers().first_tx_mono_ns, 0);
  EXPECT_EQ(core.applied(0).first_tx_mono_ns, 0);
  // WHEN a command is applied by all wheels, then wheel 1 reports it holds (CmdValid 0)
  core.OnCommand(Command(1, 11, 1000), kPeriod_ns);
  const auto c = CycleWritten(core, kPeriod_ns, 6000);
  wheels.EchoAll(core, c, kPeriod_ns);
  ASSERT_EQ(core.answers().command.seq, 11U);
  wheels.Echo(core, 1, c[1], false, kPeriod_ns);
  // THEN the sample answers nothing: one fresh wheel applies no command
  EXPECT_EQ(core.applied(1).first_tx_mono_ns, 0);
  EXPECT_EQ(core.answers().first_tx_mono_ns, 0);
}

TEST(BridgeAnswersTest, OnlyFreshWheelsCount) {
  // GIVEN command 11 applied by wheels 0 and 1 only (wheel 2 never sent telemetry)
  BridgeCore core(Config(), WheelProfile{}, 0);
  Wheels wheels;
  core.OnCommand(Command(1, 11, 1000), 0);
  const auto c = CycleWritten(core, 0, 5000);
  wheels.Echo(core, 0, c[0], true, 0);
  wheels.Echo(core, 1, c[1], true, 0);
  // THEN the sample answers 11 (the silent wheel 2 is not fresh: it does not count)
  EXPECT_EQ(core.answers().command.seq, 11U);
  // WHEN all wheels fall silent beyond the telemetry timeout (commands still arriving)
  for (int i = 1; i <= 25; ++i) {
    core.OnCommand(Command(static_cast<std::uint64_t>(1 + i), static_cast<std::uint64_t>(11 + i),
                           1000 + i), i * kPeriod_ns);
    CycleWritten(core, i * kPeriod_ns, 5000 + i);
  }
  // THEN nothing is answered
  EXPECT_FALSE(core.telemetry().wheels[0].fresh);
  EXPECT_EQ(core.answers().first_tx_mono_ns, 0);
}

TEST(BridgeAnswersTest, EchoMapsWithinTheLast128Frames) {
  // GIVEN 300 cycles, each with a new command c (seq 100 + c) written at 10000 + c ns
  BridgeCore core(Config(), WheelProfile{}, 0);
  Wheels wheels;
  std::array<std::uint8_t, kWheelCount> sent_at_280{};
  for (int c = 0; c < 300; ++c) {
    core.OnCommand(Command(static_cast<std::uint64_t>(c + 1), static_cast<std::uint64_t>(100 + c),
                           1000 + c), c * kPeriod_ns);
    const auto counters = CycleWritten(core, c * kPeriod_ns, 10000 + c);
    if (c == 280) sent_at_280 = counters;
  }
  // WHEN the wheels echo the frames of cycle 280 (19 cycles old; the 8-bit counters wrapped
  // and the same echo slot was also used at cycles 24 and 152)
  wheels.EchoAll(core, sent_at_280, 300 * kPeriod_ns);
  // THEN they map back to cycle 280's command
  EXPECT_EQ(core.answers().command.seq, 380U);
  EXPECT_EQ(core.answers().first_tx_mono_ns, 10280);
}

TEST(BridgeAnswersTest, ALockstepResendCarriesOnlyTheSilentWheelsFramesUnchanged) {
  // GIVEN command seq 21 accepted and its three frames written
  BridgeCore core(Config(), WheelProfile{}, 0);
  Wheels wheels;
  ASSERT_EQ(core.OnCommand(Command(1, 21, 1000), 0), CommandVerdict::kAccepted);
  const CycleFrames sent = core.Cycle(0);
  core.OnFramesWritten(5000);
  ASSERT_EQ(sent.wheel_frames, 3);
  // THEN before any answer every wheel's frame would go again
  EXPECT_EQ(core.UnansweredFrames(21).count, 3);
  // WHEN wheels 0 and 2 echo their frames and wheel 1 (its frame lost) is silent
  wheels.Echo(core, 0, DecodeCommand(sent.frames[0]).counter, true, 0);
  wheels.Echo(core, 2, DecodeCommand(sent.frames[2]).counter, true, 0);
  // THEN only wheel 1's frame goes again, byte for byte (the same counter: a wheel that had it
  // rejects the copy)
  const CycleFrames again = core.UnansweredFrames(21);
  ASSERT_EQ(again.count, 1);
  EXPECT_EQ(again.wheel_frames, 1);
  EXPECT_EQ(again.frames[0].can_id, sent.frames[1].can_id);
  EXPECT_EQ(again.frames[0].can_dlc, sent.frames[1].can_dlc);
  EXPECT_TRUE(std::equal(std::begin(again.frames[0].data), std::end(again.frames[0].data),
                         std::begin(sent.frames[1].data)));
  // WHEN wheel 1 echoes it too THEN nothing is left to resend, and the command is answered
  wheels.Echo(core, 1, DecodeCommand(sent.frames[1]).counter, true, 0);
  EXPECT_EQ(core.UnansweredFrames(21).count, 0);
  EXPECT_EQ(core.answers().command.seq, 21U);
}

}  // namespace
}  // namespace adcs::wheel
