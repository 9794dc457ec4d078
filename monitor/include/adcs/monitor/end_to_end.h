#pragma once
/// @file
/// End-to-end latency of the loop sensor sample → torque command → CAN frame → telemetry,
/// from the stamps the samples carry (idl/TOPICS.md). All hops are on CLOCK_MONOTONIC:
///  - sensor → command made:  command.stamp − command.answers (plant and controller on one host);
///  - sensor → command seen:  monitor receive time − command.answers. The monitor's clock and
///    the plant's: a round trip through the controller when the monitor runs on the plant's
///    host, so it stays valid when the controller is on another host;
///  - command → telemetry:    telemetry.stamp − stamp of the newest command seen before it, for
///    telemetry whose wheels' received-command count grew (the wheels took a new command, i.e.
///    the CAN frame went out and the answer came back). Telemetry carries no reference to the
///    command it reflects, so this pairs it with the newest command: an upper bound when a
///    command is overtaken;
///  - sensor → telemetry:     telemetry.stamp − answers stamp of that same command.
/// Also counts commands that answer nothing (seq 0), the same attitude twice, or in safe mode,
/// and how many attitude samples behind the newest one a command answered.

#include <cstdint>

#include "adcs/monitor/events.h"
#include "adcs/monitor/log_histogram.h"

namespace adcs::monitor {

class EndToEnd {
 public:
  /// The newest attitude sample the monitor has seen (for the answer lag).
  void ObserveAttitude(const SampleEvent& attitude) noexcept;
  void ObserveCommand(const SampleEvent& command) noexcept;
  void ObserveTelemetry(const SampleEvent& telemetry) noexcept;

  const LogHistogram& sensor_to_command_made() const noexcept { return sensor_to_command_made_; }
  const LogHistogram& sensor_to_command_seen() const noexcept { return sensor_to_command_seen_; }
  const LogHistogram& command_to_telemetry() const noexcept { return command_to_telemetry_; }
  const LogHistogram& sensor_to_telemetry() const noexcept { return sensor_to_telemetry_; }
  /// Attitude samples between the newest one seen and the one a command answered (0 = newest).
  const LogHistogram& answer_lag_samples() const noexcept { return answer_lag_; }

  std::uint64_t unanswered_commands() const noexcept { return unanswered_; }
  std::uint64_t repeated_answers() const noexcept { return repeated_; }
  std::uint64_t safe_mode_commands() const noexcept { return safe_mode_; }

 private:
  LogHistogram sensor_to_command_made_;
  LogHistogram sensor_to_command_seen_;
  LogHistogram command_to_telemetry_;
  LogHistogram sensor_to_telemetry_;
  LogHistogram answer_lag_;
  std::uint64_t newest_attitude_seq_{0};
  std::uint64_t last_answered_seq_{0};
  std::int64_t last_command_mono_ns_{0};
  std::int64_t last_command_answers_mono_ns_{0};
  std::uint64_t last_wheel_commands_rx_{0};
  bool have_telemetry_{false};
  std::uint64_t unanswered_{0};
  std::uint64_t repeated_{0};
  std::uint64_t safe_mode_{0};
};

}  // namespace adcs::monitor
