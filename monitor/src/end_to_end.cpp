#include "adcs/monitor/end_to_end.h"

namespace adcs::monitor {

void EndToEnd::ObserveAttitude(const SampleEvent& attitude) noexcept {
  if (attitude.seq > newest_attitude_seq_ || attitude.seq == 1) newest_attitude_seq_ = attitude.seq;
}

void EndToEnd::ObserveCommand(const SampleEvent& command) noexcept {
  commands_[command.seq % kCommandWindow] =
      CommandRecord{command.seq, command.src_mono_ns, command.answers_seq, command.answers_mono_ns};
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
}

void EndToEnd::ObserveTelemetry(const SampleEvent& telemetry) noexcept {
  if (telemetry.answers_seq == 0) {
    ++telemetry_nothing_;
    return;
  }
  const bool same = telemetry.answers_seq == answered_seq_ &&
                    telemetry.answers_mono_ns == answered_mono_ns_;
  if (same) return;  // the hops of this command were recorded from its first answer
  if (answered_seq_ != 0 && telemetry.answers_mono_ns < answered_mono_ns_) {
    ++telemetry_older_;
    return;
  }
  // Commands of the same writer between the previous answered one and this one were overtaken
  // (a restarted controller starts again at seq 1: no gap to count).
  if (answered_seq_ != 0 && telemetry.answers_seq > answered_seq_) {
    overtaken_ += telemetry.answers_seq - answered_seq_ - 1;
  }
  answered_seq_ = telemetry.answers_seq;
  answered_mono_ns_ = telemetry.answers_mono_ns;

  command_to_telemetry_.Record(telemetry.src_mono_ns - telemetry.answers_mono_ns);
  if (telemetry.command_frame_tx_mono_ns != 0) {
    command_to_frame_.Record(telemetry.command_frame_tx_mono_ns - telemetry.answers_mono_ns);
    frame_to_telemetry_.Record(telemetry.src_mono_ns - telemetry.command_frame_tx_mono_ns);
  }
  const CommandRecord& c = commands_[telemetry.answers_seq % kCommandWindow];
  if (c.seq != telemetry.answers_seq || c.mono_ns != telemetry.answers_mono_ns) {
    ++telemetry_unjoined_;
    return;
  }
  if (c.answers_seq != 0) sensor_to_telemetry_.Record(telemetry.src_mono_ns - c.answers_mono_ns);
}

}  // namespace adcs::monitor
