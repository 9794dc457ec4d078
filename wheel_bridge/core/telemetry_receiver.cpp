#include "adcs/wheel/core/telemetry_receiver.h"

#include <variant>

#include "adcs/wheel/protocol/codec.h"

namespace adcs::wheel {

TelemetryReceiver::TelemetryReceiver(double rotor_inertia_kgm2, std::int64_t timeout_ns) noexcept
    : rotor_inertia_kgm2_(rotor_inertia_kgm2), timeout_ns_(timeout_ns) {}

FrameStatus TelemetryReceiver::Reject(FrameStatus status) noexcept {
  ++telemetry_.rejected[static_cast<std::size_t>(status)];
  return status;
}

FrameStatus TelemetryReceiver::OnFrame(const ReceivedFrame& rx, std::int64_t now_ns) noexcept {
  const Decoded<Telemetry> d = DecodeTelemetry(rx.frame);
  if (!d.ok()) return Reject(d.status);

  if (const auto* m = std::get_if<WheelMotion>(&d.value)) {
    CounterTracker& tracker = motion_counters_[m->wheel];
    const std::uint64_t lost_before = tracker.lost();
    const FrameStatus s = tracker.Check(d.counter);
    if (s != FrameStatus::kOk) return Reject(s);
    WheelReading& w = telemetry_.wheels[m->wheel];
    w.lost_frames += tracker.lost() - lost_before;
    w.speed_rad_s = m->speed_rad_s;
    w.momentum_nms = rotor_inertia_kgm2_ * m->speed_rad_s;  // h = I_w ω (inverse of WheelSpeed)
    w.torque_nm = m->torque_nm;
    w.cmd_echo = m->cmd_counter;
    w.cmd_echo_valid = m->cmd_valid;
    w.motion_kernel_stamp_ns = rx.kernel_stamp_ns;
    w.fresh = true;
    ++w.motion_frames;
    last_motion_ns_[m->wheel] = now_ns;
    return FrameStatus::kOk;
  }
  const auto& h = std::get<WheelHealth>(d.value);
  CounterTracker& tracker = health_counters_[h.wheel];
  const std::uint64_t lost_before = tracker.lost();
  const FrameStatus s = tracker.Check(d.counter);
  if (s != FrameStatus::kOk) return Reject(s);
  WheelReading& w = telemetry_.wheels[h.wheel];
  w.lost_frames += tracker.lost() - lost_before;
  w.current_a = h.current_a;
  w.temperature_degc = h.temperature_degc;
  w.status = h.status;
  w.last_cmd_counter = h.last_cmd_counter;
  w.wheel_rx_errors = h.rx_error_count;
  ++w.health_frames;
  return FrameStatus::kOk;
}

void TelemetryReceiver::CheckTimeouts(std::int64_t now_ns) noexcept {
  for (std::size_t k = 0; k < telemetry_.wheels.size(); ++k) {
    WheelReading& w = telemetry_.wheels[k];
    if (w.fresh && now_ns - last_motion_ns_[k] > timeout_ns_) {
      w.fresh = false;
      ++w.timeouts;
      motion_counters_[k].Reset();
      health_counters_[k].Reset();
    }
  }
}

}  // namespace adcs::wheel
