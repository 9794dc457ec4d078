// The monitor's exact end-to-end join: telemetry.answers.seq == command.stamp.seq, then
// command.answers = the attitude sample (EndToEnd).
#include "adcs/monitor/end_to_end.h"

#include <gtest/gtest.h>

namespace adcs::monitor {
namespace {

constexpr std::int64_t kMs_ns = 1'000'000;

// Command `seq` made at mono_ns, answering attitude `attitude_seq` stamped at attitude_ns.
SampleEvent Command(std::uint64_t seq, std::int64_t mono_ns, std::uint64_t attitude_seq,
                    std::int64_t attitude_ns) {
  SampleEvent e;
  e.seq = seq;
  e.src_mono_ns = mono_ns;
  e.rx_mono_ns = mono_ns + 100'000;
  e.answers_seq = attitude_seq;
  e.answers_mono_ns = attitude_ns;
  e.satellite_id = 1;
  return e;
}

// Telemetry `seq` made at mono_ns answering command (command_seq, command_ns) whose frames
// were first written at tx_ns.
SampleEvent Telemetry(std::uint64_t seq, std::int64_t mono_ns, std::uint64_t command_seq,
                      std::int64_t command_ns, std::int64_t tx_ns) {
  SampleEvent e;
  e.seq = seq;
  e.src_mono_ns = mono_ns;
  e.rx_mono_ns = mono_ns + 50'000;
  e.answers_seq = command_seq;
  e.answers_mono_ns = command_ns;
  e.command_frame_tx_mono_ns = tx_ns;
  e.satellite_id = 1;
  return e;
}

TEST(EndToEndTest, JoinsTelemetryToItsCommandAndThatCommandToItsAttitude) {
  // GIVEN attitude 7 at 10 ms, command 3 answering it made at 10.3 ms, its frames written at
  // 10.5 ms, and telemetry answering command 3 made at 12 ms
  EndToEnd e;
  e.ObserveCommand(Command(3, 10'300'000, 7, 10 * kMs_ns));
  // WHEN the telemetry arrives, then twice more still answering command 3
  e.ObserveTelemetry(Telemetry(1, 12 * kMs_ns, 3, 10'300'000, 10'500'000));
  e.ObserveTelemetry(Telemetry(2, 13 * kMs_ns, 3, 10'300'000, 10'500'000));
  e.ObserveTelemetry(Telemetry(3, 14 * kMs_ns, 3, 10'300'000, 10'500'000));
  // THEN each hop is recorded once, from the first answer, with its exact value
  ASSERT_EQ(e.sensor_to_telemetry().count(), 1U);
  EXPECT_EQ(e.sensor_to_telemetry().min(), 2 * kMs_ns);
  EXPECT_EQ(e.command_to_frame().min(), 200'000);
  EXPECT_EQ(e.frame_to_telemetry().min(), 1'500'000);
  EXPECT_EQ(e.command_to_telemetry().min(), 1'700'000);
  EXPECT_EQ(e.telemetry_unjoined(), 0U);
}

TEST(EndToEndTest, TelemetryAnsweringAnOlderCommandIsCountedNotRecorded) {
  // GIVEN commands 1 and 2 and telemetry that answered command 2
  EndToEnd e;
  e.ObserveCommand(Command(1, 1 * kMs_ns, 1, 0));
  e.ObserveCommand(Command(2, 2 * kMs_ns, 2, 1 * kMs_ns));
  e.ObserveTelemetry(Telemetry(1, 5 * kMs_ns, 2, 2 * kMs_ns, 3 * kMs_ns));
  // WHEN a later telemetry sample answers command 1 (a lagging wheel)
  e.ObserveTelemetry(Telemetry(2, 6 * kMs_ns, 1, 1 * kMs_ns, 2 * kMs_ns));
  // THEN it is counted as answering an older command and adds no hop
  EXPECT_EQ(e.telemetry_answering_older(), 1U);
  EXPECT_EQ(e.command_to_telemetry().count(), 1U);
  EXPECT_EQ(e.sensor_to_telemetry().count(), 1U);
  EXPECT_EQ(e.sensor_to_telemetry().min(), 4 * kMs_ns);
}

TEST(EndToEndTest, OvertakenCommandsAreCounted) {
  // GIVEN commands 1..5, of which telemetry answered 1 and then 5
  EndToEnd e;
  for (std::uint64_t k = 1; k <= 5; ++k) {
    const auto t = static_cast<std::int64_t>(k) * kMs_ns;
    e.ObserveCommand(Command(k, t, k, t - 500'000));
  }
  e.ObserveTelemetry(Telemetry(1, 1'800'000, 1, 1 * kMs_ns, 1'200'000));
  e.ObserveTelemetry(Telemetry(2, 5'800'000, 5, 5 * kMs_ns, 5'200'000));
  // THEN 2, 3 and 4 were overtaken (made, never answered), and 1 and 5 each joined exactly
  EXPECT_EQ(e.commands_overtaken(), 3U);
  ASSERT_EQ(e.sensor_to_telemetry().count(), 2U);
  EXPECT_EQ(e.sensor_to_telemetry().min(), 1'300'000);
  EXPECT_EQ(e.sensor_to_telemetry().max(), 1'300'000);
}

TEST(EndToEndTest, TelemetryAnsweringNothingRecordsNoHop) {
  // GIVEN a command WHEN telemetry answers seq 0 (model wheels, fail safe, no command yet)
  EndToEnd e;
  e.ObserveCommand(Command(1, 1 * kMs_ns, 1, 0));
  e.ObserveTelemetry(Telemetry(1, 2 * kMs_ns, 0, 0, 0));
  e.ObserveTelemetry(Telemetry(2, 3 * kMs_ns, 0, 0, 0));
  // THEN it is counted and no hop is recorded
  EXPECT_EQ(e.telemetry_answering_nothing(), 2U);
  EXPECT_EQ(e.command_to_telemetry().count(), 0U);
  EXPECT_EQ(e.sensor_to_telemetry().count(), 0U);
  EXPECT_EQ(e.command_to_frame().count(), 0U);
}

TEST(EndToEndTest, UnseenCommandGivesTelemetryHopsButNoSensorHop) {
  // GIVEN telemetry answering command 9 that the monitor never received
  EndToEnd e;
  e.ObserveTelemetry(Telemetry(1, 4 * kMs_ns, 9, 1 * kMs_ns, 2 * kMs_ns));
  // THEN the hops from the telemetry's own stamps are recorded, the join is counted as missing
  EXPECT_EQ(e.telemetry_unjoined(), 1U);
  EXPECT_EQ(e.command_to_frame().min(), 1 * kMs_ns);
  EXPECT_EQ(e.frame_to_telemetry().min(), 2 * kMs_ns);
  EXPECT_EQ(e.sensor_to_telemetry().count(), 0U);
}

TEST(EndToEndTest, CommandAnsweringNoAttitudeJoinsWithoutASensorHop) {
  // GIVEN a command that answers no attitude (seq 0) WHEN telemetry answers that command
  EndToEnd e;
  e.ObserveCommand(Command(1, 1 * kMs_ns, 0, 0));
  e.ObserveTelemetry(Telemetry(1, 3 * kMs_ns, 1, 1 * kMs_ns, 0));
  // THEN command -> telemetry is recorded, sensor -> telemetry is not, and without a frame
  // time (not via CAN) there is no frame hop
  EXPECT_EQ(e.command_to_telemetry().min(), 2 * kMs_ns);
  EXPECT_EQ(e.sensor_to_telemetry().count(), 0U);
  EXPECT_EQ(e.command_to_frame().count(), 0U);
  EXPECT_EQ(e.telemetry_unjoined(), 0U);
  EXPECT_EQ(e.unanswered_commands(), 1U);
}

TEST(EndToEndTest, RestartedControllerIsNotAnOlderCommand) {
  // GIVEN telemetry that answered command 50 WHEN the controller restarts (seq 1, newer stamp)
  EndToEnd e;
  e.ObserveCommand(Command(50, 50 * kMs_ns, 50, 49 * kMs_ns));
  e.ObserveTelemetry(Telemetry(1, 52 * kMs_ns, 50, 50 * kMs_ns, 51 * kMs_ns));
  e.ObserveCommand(Command(1, 100 * kMs_ns, 99, 99 * kMs_ns));
  e.ObserveTelemetry(Telemetry(2, 103 * kMs_ns, 1, 100 * kMs_ns, 101 * kMs_ns));
  // THEN the new command's telemetry is joined and nothing is counted as older or overtaken
  EXPECT_EQ(e.telemetry_answering_older(), 0U);
  EXPECT_EQ(e.commands_overtaken(), 0U);
  ASSERT_EQ(e.sensor_to_telemetry().count(), 2U);
  EXPECT_EQ(e.sensor_to_telemetry().max(), 4 * kMs_ns);
}

}  // namespace
}  // namespace adcs::monitor
