#pragma once
/// @file
/// One simulated reaction wheel, speaking a profile (wheel_profile.h): the commanded torque is
/// limited (LimitWheelTorque), followed with the first-order lag τw (WheelTorqueRate, eq. 5),
/// and integrated into momentum h [N m s] and speed ω = h / I_w (WheelSpeed). A speed-mode
/// wheel closes its own loop: T_cmd = I_w (ω_ref − ω) / τ_s. All formulas come from the
/// plant's wheel_model.h. Explicit Euler at the emulator step.

#include "adcs/wheel/profile/wheel_profile.h"

namespace adcs::wheel {

class SimulatedWheel {
 public:
  explicit SimulatedWheel(const WheelProfile& profile) noexcept : profile_(profile) {}

  /// Torque mode: the commanded torque T_w [N m] (limited inside).
  void CommandTorque(double torque_cmd_nm) noexcept;
  /// Speed mode: the speed reference [rad/s].
  void CommandSpeed(double speed_ref_radps) noexcept;
  /// Fail safe: zero commanded torque (a speed wheel stops accelerating).
  void Hold() noexcept;
  /// Advances by dt_s [s] > 0. A stuck rotor has zero speed, momentum and torque.
  void Step(double dt_s, bool stuck) noexcept;

  double speed_radps() const noexcept { return speed_radps_; }
  double momentum_nms() const noexcept { return momentum_nms_; }
  double torque_nm() const noexcept { return torque_nm_; }
  /// True when the last step's command exceeded the torque limit.
  bool limited() const noexcept { return limited_; }
  bool holding() const noexcept { return holding_; }

 private:
  WheelProfile profile_;
  bool holding_{true};
  double torque_cmd_nm_{0.0};
  double speed_ref_radps_{0.0};
  double torque_nm_{0.0};
  double momentum_nms_{0.0};
  double speed_radps_{0.0};
  bool limited_{false};
};

}  // namespace adcs::wheel
