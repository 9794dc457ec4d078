#pragma once
/// @file
/// Turns the torque to apply this cycle into one command frame per wheel, as the profile says:
///   torque mode: TorqueCommand with LimitWheelTorque(T_w, limit);
///   speed mode:  SpeedCommand with the reference advanced by Δω = T·dt / I_w per cycle
///                (T limited as above, dt the command period), clamped to ±max speed.
/// In fail-safe (watchdog) the frames carry the Failsafe bit: zero torque, or in speed mode the
/// reference is held (zero torque for a speed loop) and re-seeded from the measured speed when
/// commands return, so the wheel does not jump. Each id has its own rolling counter.

#include <array>
#include <cstdint>

#include <linux/can.h>

#include "adcs/wheel/core/wheel_telemetry.h"
#include "adcs/wheel/profile/wheel_profile.h"
#include "adcs/wheel/protocol/signal_table.h"

namespace adcs::wheel {

class CommandEncoder {
 public:
  /// @param command_period_s  dt between cycles [s] > 0 (speed mode's Δω).
  CommandEncoder(const WheelProfile& profile, double command_period_s) noexcept;

  /// The three frames of this cycle. `torque_cmd_nm` is ignored when failsafe is true.
  /// `telemetry` seeds speed references (speed mode) from measured speeds.
  std::array<can_frame, kWheelCount> Encode(const std::array<double, kWheelCount>& torque_cmd_nm,
                                            bool failsafe,
                                            const WheelTelemetrySet& telemetry) noexcept;

  /// Current speed references [rad/s] (speed mode).
  const std::array<double, kWheelCount>& speed_refs() const noexcept { return speed_ref_rad_s_; }
  /// True when this cycle's torque was clamped by the limit, per wheel.
  const std::array<bool, kWheelCount>& limited() const noexcept { return limited_; }

 private:
  WheelProfile profile_;
  double command_period_s_;
  std::array<std::uint8_t, kWheelCount> counters_{};
  std::array<double, kWheelCount> speed_ref_rad_s_{};
  std::array<bool, kWheelCount> seeded_{};
  std::array<bool, kWheelCount> limited_{};
};

}  // namespace adcs::wheel
