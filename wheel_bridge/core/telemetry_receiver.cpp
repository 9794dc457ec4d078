#include "adcs/wheel/core/telemetry_receiver.h"

#include <algorithm>
#include <cmath>
#include <variant>

#include "adcs/wheel/protocol/codec.h"

namespace adcs::wheel {

SpeedPlausibility SpeedPlausibility::FromProfile(const WheelProfile& profile) noexcept {
  return SpeedPlausibility{profile.max_speed_radps,
                           profile.torque_limit_nm / profile.rotor_inertia_kgm2};
}

bool SpeedPlausibility::Plausible(double speed_radps) const noexcept {
  return std::abs(speed_radps) <= max_speed_radps + kSlack_radps;  // false for NaN
}

bool SpeedPlausibility::Plausible(double speed_radps, double last_radps,
                                  std::int64_t dt_ns) const noexcept {
  const double dt_s = static_cast<double>(std::max<std::int64_t>(dt_ns, 0)) * 1e-9;
  const double reach_radps = kAccelMargin * max_accel_radps2 * dt_s + kSlack_radps;
  return Plausible(speed_radps) && std::abs(speed_radps - last_radps) <= reach_radps;
}

TelemetryReceiver::TelemetryReceiver(double rotor_inertia_kgm2, std::int64_t timeout_ns) noexcept
    : TelemetryReceiver(rotor_inertia_kgm2, timeout_ns, SpeedPlausibility{}) {}

TelemetryReceiver::TelemetryReceiver(double rotor_inertia_kgm2, std::int64_t timeout_ns,
                                     const SpeedPlausibility& plausibility) noexcept
    : rotor_inertia_kgm2_(rotor_inertia_kgm2), timeout_ns_(timeout_ns), plausibility_(plausibility) {}

FrameStatus TelemetryReceiver::Reject(FrameStatus status) noexcept {
  ++telemetry_.rejected[static_cast<std::size_t>(status)];
  return status;
}

bool TelemetryReceiver::AdvanceRun(std::size_t k, const WheelMotion& m, std::uint8_t counter,
                                   std::int64_t now_ns) noexcept {
  PresenceCounters& p = presence_[k];
  const WheelReading& w = telemetry_.wheels[k];
  const bool plausible =
      speed_known_[k] ? plausibility_.Plausible(m.speed_radps, w.speed_radps, now_ns - last_motion_ns_[k])
                      : plausibility_.Plausible(m.speed_radps);
  if (!plausible) {
    ++p.implausible_speed;  // not the wheel's frame: dropped, the run goes on without it
    return false;
  }
  if (run_length_[k] > 0 && counter == static_cast<std::uint8_t>(run_counter_[k] + 1)) {
    ++run_length_[k];
  } else {
    if (run_length_[k] > 0) ++p.run_restarts;
    run_length_[k] = 1;
  }
  run_counter_[k] = counter;
  if (run_length_[k] < kPresenceRun) {
    ++p.held_frames;
    return false;
  }
  run_length_[k] = 0;
  ++p.presences;
  // The counter check takes over from the run's last frame; health starts afresh too.
  motion_counters_[k].Reset();
  static_cast<void>(motion_counters_[k].Check(counter));
  health_counters_[k].Reset();
  return true;
}

FrameStatus TelemetryReceiver::OnFrame(const ReceivedFrame& rx, std::int64_t now_ns) noexcept {
  last_frame_used_ = false;
  const Decoded<Telemetry> d = DecodeTelemetry(rx.frame);
  if (!d.ok()) return Reject(d.status);

  if (const auto* m = std::get_if<WheelMotion>(&d.value)) {
    WheelReading& w = telemetry_.wheels[m->wheel];
    if (!w.fresh) {
      if (!AdvanceRun(m->wheel, *m, d.counter, now_ns)) return FrameStatus::kOk;  // held back
    } else {
      CounterTracker& tracker = motion_counters_[m->wheel];
      const std::uint64_t lost_before = tracker.lost();
      const FrameStatus s = tracker.Check(d.counter);
      if (s != FrameStatus::kOk) return Reject(s);
      w.lost_frames += tracker.lost() - lost_before;
    }
    w.speed_radps = m->speed_radps;
    w.momentum_nms = rotor_inertia_kgm2_ * m->speed_radps;  // h = I_w ω (inverse of WheelSpeed)
    w.torque_nm = m->torque_nm;
    w.cmd_echo = m->cmd_counter;
    w.cmd_echo_valid = m->cmd_valid;
    w.motion_kernel_stamp_ns = rx.kernel_stamp_ns;
    w.fresh = true;
    ++w.motion_frames;
    last_motion_ns_[m->wheel] = now_ns;
    speed_known_[m->wheel] = true;
    last_frame_used_ = true;
    return FrameStatus::kOk;
  }
  const auto& h = std::get<WheelHealth>(d.value);
  WheelReading& w = telemetry_.wheels[h.wheel];
  if (!w.fresh) {
    ++presence_[h.wheel].held_frames;  // health of a wheel that is not present: held back
    return FrameStatus::kOk;
  }
  CounterTracker& tracker = health_counters_[h.wheel];
  const std::uint64_t lost_before = tracker.lost();
  const FrameStatus s = tracker.Check(d.counter);
  if (s != FrameStatus::kOk) return Reject(s);
  w.lost_frames += tracker.lost() - lost_before;
  w.current_a = h.current_a;
  w.temperature_degc = h.temperature_degc;
  w.status = h.status;
  w.last_cmd_counter = h.last_cmd_counter;
  w.wheel_rx_errors = h.rx_error_count;
  ++w.health_frames;
  last_frame_used_ = true;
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
      run_length_[k] = 0;  // re-armed: presence needs a new run
    }
  }
}

}  // namespace adcs::wheel
