#include "telemetry_sample.h"

#include <cmath>
#include <limits>

namespace adcs::wheel {

std::uint32_t ToBusStateConst(BusState state) noexcept {
  switch (state) {
    case BusState::kActive: return adcs::msg::BUS_STATE_ERROR_ACTIVE;
    case BusState::kErrorWarning: return adcs::msg::BUS_STATE_ERROR_WARNING;
    case BusState::kErrorPassive: return adcs::msg::BUS_STATE_ERROR_PASSIVE;
    case BusState::kBusOff: return adcs::msg::BUS_STATE_BUS_OFF;
    case BusState::kDown: return adcs::msg::BUS_STATE_DOWN;
  }
  return adcs::msg::BUS_STATE_NONE;
}

std::uint64_t FillTelemetrySample(const BridgeCore& core, std::uint64_t rejected_before,
                                  adcs::msg::WheelTelemetry& sample) noexcept {
  const WheelTelemetrySet& t = core.telemetry();
  const BridgeStatus status = core.status();
  const std::uint64_t rejected = t.rejected_total();
  const bool bus_lost = status.bus_state == BusState::kBusOff || status.bus_state == BusState::kDown;
  sample.sim_time_s(std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k < t.wheels.size(); ++k) {
    const WheelReading& w = t.wheels[k];
    adcs::msg::WheelState& s = sample.wheels()[k];
    s.speed_radps(w.speed_radps);
    s.momentum_nms(w.momentum_nms);
    s.applied_torque_nm(w.torque_nm);
    s.temperature_c(w.temperature_degc);
    std::uint32_t bits = 0;
    if (w.status.enabled) bits |= adcs::msg::WHEEL_STATUS_ENABLED;
    if (core.encoder().limited()[k] || w.status.torque_limited) bits |= adcs::msg::WHEEL_STATUS_SATURATED;
    if (status.failsafe || w.status.watchdog_tripped) bits |= adcs::msg::WHEEL_STATUS_SAFE;
    s.status(bits);
    std::uint32_t faults = 0;
    if (!w.fresh || bus_lost) faults |= adcs::msg::WHEEL_FAULT_TIMEOUT;
    if (w.status.over_temperature) faults |= adcs::msg::WHEEL_FAULT_OVERTEMP;
    if (std::abs(w.speed_radps) > core.profile().max_speed_radps) faults |= adcs::msg::WHEEL_FAULT_OVERSPEED;
    if (rejected != rejected_before) faults |= adcs::msg::WHEEL_FAULT_BAD_FRAME;
    s.faults(faults);
    s.commands_rx(status.commands_accepted);
    s.telemetry_tx(w.motion_frames + w.health_frames);
    s.errors(w.lost_frames + w.wheel_rx_errors + rejected + status.bus.error_frames);
    const FrameOrigin& applied = core.applied(k);
    s.answers_seq(w.fresh && applied.first_tx_mono_ns != 0 ? applied.command.seq : 0);
  }
  const FrameOrigin answers = core.answers();
  sample.answers().seq(answers.first_tx_mono_ns != 0 ? answers.command.seq : 0);
  sample.answers().mono_ns(answers.first_tx_mono_ns != 0 ? answers.command.mono_ns : 0);
  sample.answers().real_ns(answers.first_tx_mono_ns != 0 ? answers.command.real_ns : 0);
  sample.command_frame_tx_mono_ns(answers.first_tx_mono_ns);
  sample.bus_state(ToBusStateConst(status.bus_state));
  sample.bus_error_frames(status.bus.error_frames);
  sample.bus_off_episodes(status.bus.bus_off);
  sample.frames_dropped_on_write(status.bus.dropped_on_write());
  sample.frames_rejected(rejected);
  return rejected;
}

}  // namespace adcs::wheel
