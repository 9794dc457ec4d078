#include "adcs/monitor/end_to_end.h"

namespace adcs::monitor {

void EndToEnd::ObserveAttitude(const SampleEvent& attitude) noexcept {
  if (attitude.seq > newest_attitude_seq_ || attitude.seq == 1) newest_attitude_seq_ = attitude.seq;
}

void EndToEnd::ObserveCommand(const SampleEvent& command) noexcept {
  if (command.safe_mode) ++safe_mode_;
  if (command.answers_seq == 0) {
    ++unanswered_;
    return;
  }
  if (command.answers_seq == last_answered_seq_) ++repeated_;
  last_answered_seq_ = command.answers_seq;
  sensor_to_command_made_.Record(command.src_mono_ns - command.answers_mono_ns);
  sensor_to_command_seen_.Record(command.rx_mono_ns - command.answers_mono_ns);
  if (newest_attitude_seq_ >= command.answers_seq) {
    answer_lag_.Record(static_cast<std::int64_t>(newest_attitude_seq_ - command.answers_seq));
  }
  last_command_mono_ns_ = command.src_mono_ns;
  last_command_answers_mono_ns_ = command.answers_mono_ns;
}

void EndToEnd::ObserveTelemetry(const SampleEvent& telemetry) noexcept {
  const bool took_new_command =
      have_telemetry_ && telemetry.wheel_commands_rx > last_wheel_commands_rx_;
  have_telemetry_ = true;
  last_wheel_commands_rx_ = telemetry.wheel_commands_rx;
  if (!took_new_command || last_command_mono_ns_ == 0) return;
  if (telemetry.src_mono_ns < last_command_mono_ns_) return;  // made before that command
  command_to_telemetry_.Record(telemetry.src_mono_ns - last_command_mono_ns_);
  sensor_to_telemetry_.Record(telemetry.src_mono_ns - last_command_answers_mono_ns_);
}

}  // namespace adcs::monitor
