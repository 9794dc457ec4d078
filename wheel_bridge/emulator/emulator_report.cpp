#include "adcs/wheel/emulator/emulator_report.h"

#include <fmt/format.h>

#include "adcs/wheel/protocol/signal_table.h"

namespace adcs::wheel {

std::string DescribeRun(const WheelEmulator& emulator, const CanSocket& socket) {
  const EmulatorCounters& c = emulator.counters();
  const CanSocketCounters& io = socket.counters();
  std::string out = fmt::format(
      "cycles={} frames_handled={} commands_accepted={} heartbeats={} heartbeats_rejected={} "
      "watchdog_trips={}", c.cycles, c.frames_handled, c.commands_accepted, c.heartbeats,
      c.heartbeats_rejected, c.watchdog_trips);
  for (int s = 1; s < kFrameStatusCount; ++s) {
    out += fmt::format(" rejected_{}={}", ToString(static_cast<FrameStatus>(s)),
                       c.rejected[static_cast<std::size_t>(s)]);
  }
  out += fmt::format(" wrong_mode={} telemetry_sent={} telemetry_send_failed={}", c.wrong_mode,
                     c.telemetry_sent, c.telemetry_send_failed);
  if (c.lockstep_steps + c.lockstep_idle > 0) {
    out += fmt::format(" lockstep_steps={} lockstep_idle={}", c.lockstep_steps, c.lockstep_idle);
  }
  for (int k = 0; k < kFaultKindCount; ++k) {
    out += fmt::format(" fault_{}={}", kFaultNames[static_cast<std::size_t>(k)],
                       c.faults_injected[static_cast<std::size_t>(k)]);
  }
  out += fmt::format(" tx_queue_full={} tx_down={} rx_frames={} rx_errors={} rx_error_frames={}"
                     " rx_queue_drops={}", io.tx_queue_full, io.tx_down, io.received, io.rx_errors,
                     io.error_frames, socket.receive_queue_drops());
  return out;
}

std::vector<can_filter> EmulatorFilters() {
  return {can_filter{kBridgeHeartbeatMsg.base_id, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG},
          can_filter{kTorqueCommandMsg.base_id, 0x7E0U | CAN_EFF_FLAG | CAN_RTR_FLAG}};
}

}  // namespace adcs::wheel
