#pragma once
/// @file
/// End-to-end latency of the loop sensor sample → torque command → CAN frame → telemetry,
/// exactly, from the stamps the samples carry (idl/TOPICS.md). All hops are on CLOCK_MONOTONIC
/// (plant, controller and bridge on one host):
///  - sensor → command made:  command.stamp − command.answers;
///  - sensor → command seen:  monitor receive time − command.answers (a round trip through the
///    controller when the monitor runs on the plant's host);
///  - command → frame:        telemetry.command_frame_tx_mono_ns − telemetry.answers, i.e. the
///    command's stamp to the bridge's first write of CAN frames carrying it;
///  - frame → telemetry:      telemetry.stamp − telemetry.command_frame_tx_mono_ns (wheel applies
///    the frame, answers with an echo of it, the bridge publishes);
///  - command → telemetry:    telemetry.stamp − telemetry.answers;
///  - sensor → telemetry:     telemetry.stamp − answers of the command joined by seq
///    (telemetry.answers.seq == command.stamp.seq, same command mono stamp).
/// Telemetry hops are recorded once per command, from the first telemetry sample that answers
/// it (later samples reflecting the same command are not new answers). Counted, never recorded:
/// telemetry answering nothing (answers.seq 0: model wheels, fail safe, no command yet),
/// telemetry answering an older command than one already answered (a lagging wheel, reordering),
/// commands overtaken (made, but the next answered command came first: seq gap between
/// successive answered commands), and telemetry whose command the monitor has not seen
/// (no sensor → telemetry hop). Also counts commands that answer nothing (seq 0), the same
/// attitude twice, or in safe mode, and how many attitude samples behind the newest one a
/// command answered. Fixed memory: the last kCommandWindow commands are kept for the join.

#include <array>
#include <cstdint>

#include "adcs/monitor/events.h"
#include "adcs/monitor/log_histogram.h"

namespace adcs::monitor {

class EndToEnd {
 public:
  /// Commands remembered for the telemetry join (by seq modulo the window).
  static constexpr std::size_t kCommandWindow = 1024;

  /// The newest attitude sample the monitor has seen (for the answer lag).
  void ObserveAttitude(const SampleEvent& attitude) noexcept;
  void ObserveCommand(const SampleEvent& command) noexcept;
  /// A wheel telemetry sample: answers_* is the command it answers (seq 0 = none).
  void ObserveTelemetry(const SampleEvent& telemetry) noexcept;

  const LogHistogram& sensor_to_command_made() const noexcept { return sensor_to_command_made_; }
  const LogHistogram& sensor_to_command_seen() const noexcept { return sensor_to_command_seen_; }
  const LogHistogram& command_to_frame() const noexcept { return command_to_frame_; }
  const LogHistogram& frame_to_telemetry() const noexcept { return frame_to_telemetry_; }
  const LogHistogram& command_to_telemetry() const noexcept { return command_to_telemetry_; }
  const LogHistogram& sensor_to_telemetry() const noexcept { return sensor_to_telemetry_; }
  /// Attitude samples between the newest one seen and the one a command answered (0 = newest).
  const LogHistogram& answer_lag_samples() const noexcept { return answer_lag_; }

  std::uint64_t unanswered_commands() const noexcept { return unanswered_; }
  std::uint64_t repeated_answers() const noexcept { return repeated_; }
  std::uint64_t safe_mode_commands() const noexcept { return safe_mode_; }
  std::uint64_t telemetry_answering_nothing() const noexcept { return telemetry_nothing_; }
  std::uint64_t telemetry_answering_older() const noexcept { return telemetry_older_; }
  std::uint64_t telemetry_unjoined() const noexcept { return telemetry_unjoined_; }
  std::uint64_t commands_overtaken() const noexcept { return overtaken_; }

 private:
  struct CommandRecord {
    std::uint64_t seq{0};
    std::int64_t mono_ns{0};
    std::uint64_t answers_seq{0};
    std::int64_t answers_mono_ns{0};
  };
  LogHistogram sensor_to_command_made_;
  LogHistogram sensor_to_command_seen_;
  LogHistogram command_to_frame_;
  LogHistogram frame_to_telemetry_;
  LogHistogram command_to_telemetry_;
  LogHistogram sensor_to_telemetry_;
  LogHistogram answer_lag_;
  std::array<CommandRecord, kCommandWindow> commands_{};
  std::uint64_t newest_attitude_seq_{0};
  std::uint64_t last_answered_seq_{0};
  // The newest command answered by telemetry so far (seq 0: none yet).
  std::uint64_t answered_seq_{0};
  std::int64_t answered_mono_ns_{0};
  std::uint64_t unanswered_{0};
  std::uint64_t repeated_{0};
  std::uint64_t safe_mode_{0};
  std::uint64_t telemetry_nothing_{0};
  std::uint64_t telemetry_older_{0};
  std::uint64_t telemetry_unjoined_{0};
  std::uint64_t overtaken_{0};
};

}  // namespace adcs::monitor
