#pragma once
/// @file
/// Turns the torque to apply this cycle into one command frame per wheel, as the profile says:
///   torque mode: TorqueCommand with LimitWheelTorque(T_w, limit);
///   speed mode:  SpeedCommand with the reference advanced by Δω = T·dt / I_w per cycle
///                (T limited as above, dt the command period), clamped to ±max speed.
/// In fail-safe (watchdog) the frames carry the Failsafe bit: zero torque, or in speed mode the
/// reference is held (zero torque for a speed loop) and re-seeded from the measured speed when
/// commands return, so the wheel does not jump. Each id has its own rolling counter.
///
/// Speed-mode seeds. The reference is seeded only from a present wheel (WheelReading::fresh)
/// and only with a plausible speed (SpeedPlausibility): within the profile's maximum and
/// reachable, at kAccelMargin · torque_limit / I_w, from the last plausible speed this encoder
/// saw of that wheel in the time since. An implausible seed is counted (seeds_rejected) and
/// never used: the wheel stays held and the next cycle tries again. A wheel never seeded (or
/// not since the last fail-safe) is held while it is not present; a seeded wheel keeps its
/// reference, stepped by the commands only, through a telemetry timeout (its commands still
/// reach it, as torque frames do in torque mode). No allocation.

#include <array>
#include <cstdint>

#include <linux/can.h>

#include "adcs/wheel/core/telemetry_receiver.h"
#include "adcs/wheel/core/wheel_telemetry.h"
#include "adcs/wheel/profile/wheel_profile.h"
#include "adcs/wheel/protocol/signal_table.h"

namespace adcs::wheel {

class CommandEncoder {
 public:
  /// @param command_period_s  dt between cycles [s] > 0 (speed mode's Δω).
  CommandEncoder(const WheelProfile& profile, double command_period_s) noexcept;

  /// The three frames of this cycle at now_ns (CLOCK_MONOTONIC [ns]). `torque_cmd_nm` is
  /// ignored when failsafe is true. `telemetry` seeds speed references (speed mode) from
  /// measured speeds.
  std::array<can_frame, kWheelCount> Encode(const std::array<double, kWheelCount>& torque_cmd_nm,
                                            bool failsafe, const WheelTelemetrySet& telemetry,
                                            std::int64_t now_ns) noexcept;

  /// Current speed references [rad/s] (speed mode).
  const std::array<double, kWheelCount>& speed_refs() const noexcept { return speed_ref_radps_; }
  /// True when this cycle's torque was clamped by the limit, per wheel.
  const std::array<bool, kWheelCount>& limited() const noexcept { return limited_; }
  /// True while wheel k's reference is seeded (speed mode: its frames carry no Failsafe bit).
  bool seeded(std::size_t k) const noexcept { return seeded_[k]; }
  /// Implausible seeds refused, per wheel (speed mode).
  const std::array<std::uint64_t, kWheelCount>& seeds_rejected() const noexcept { return seeds_rejected_; }

 private:
  /// Speed mode: whether present wheel k's measured speed is plausible at now_ns; a plausible
  /// one becomes the last known speed.
  bool TrackSpeed(std::size_t k, const WheelReading& measured, std::int64_t now_ns) noexcept;

  WheelProfile profile_;
  double command_period_s_;
  SpeedPlausibility plausibility_;
  std::array<std::uint8_t, kWheelCount> counters_{};
  std::array<double, kWheelCount> speed_ref_radps_{};
  std::array<bool, kWheelCount> seeded_{};
  std::array<bool, kWheelCount> limited_{};
  std::array<bool, kWheelCount> speed_known_{};         ///< A plausible speed was seen.
  std::array<double, kWheelCount> known_speed_radps_{};  ///< The last plausible speed [rad/s].
  std::array<std::int64_t, kWheelCount> known_ns_{};     ///< When it was seen [ns].
  std::array<std::uint64_t, kWheelCount> seeds_rejected_{};
};

}  // namespace adcs::wheel
