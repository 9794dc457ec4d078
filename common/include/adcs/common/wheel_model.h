#pragma once
/// @file
/// The reaction-wheel formulas of eqs. (5)–(8), one implementation shared by the plant, the
/// wheel emulator and the bridge (in common/, so neither part includes the other). Per wheel, scalar: the wheel torque ḣ_w [N m] follows the
/// commanded torque T_w [N m] with a first-order lag, after T_w is limited to ±limit.

#include <algorithm>
#include <cmath>

namespace adcs {

/// The commanded wheel torque as the wheel can deliver it: clamped to ±limit_nm [N m].
/// A NaN command gives 0 (fail safe).
constexpr double LimitWheelTorque(double torque_cmd_nm, double limit_nm) {
  if (!(torque_cmd_nm == torque_cmd_nm)) return 0.0;  // NaN
  return std::clamp(torque_cmd_nm, -limit_nm, limit_nm);
}

/// Eq. (5): d(ḣ_w)/dt = (T_w − ḣ_w) / τw [N m/s], T_w already limited.
constexpr double WheelTorqueRate(double wheel_torque_nm, double limited_cmd_nm,
                                 double time_constant_s) {
  return (limited_cmd_nm - wheel_torque_nm) / time_constant_s;
}

/// Wheel spin rate relative to the body [rad/s] from its momentum [N m s].
constexpr double WheelSpeed(double wheel_momentum_nms, double rotor_inertia_kgm2) {
  return wheel_momentum_nms / rotor_inertia_kgm2;
}

}  // namespace adcs
