#pragma once
/// @file
/// A wheel profile: how a particular wheel product is commanded and what it can do. Selected by
/// a YAML file in deploy/wheels/ (torque_mode.yaml is the default); another vendor's wheel is a
/// new file, not new code. Both the bridge and the wheel emulator read the same file.

#include <string>

namespace adcs::wheel {

/// How the wheel is commanded.
enum class WheelMode {
  kTorque,  ///< TorqueCommand frames carry T_w [N m].
  kSpeed,   ///< SpeedCommand frames carry a speed reference; the bridge turns each torque
            ///< command into a reference step Δω = T_w·dt / I_w (CubeSpace CubeWheel style).
};

/// One wheel product. All three wheels of the rig use the same profile.
struct WheelProfile {
  std::string name{"paper-torque"};
  WheelMode mode{WheelMode::kTorque};
  /// Torque limit |T_w| <= limit [N m], applied by the bridge before sending (wheel_model.h).
  double torque_limit_nm{1.0};
  /// Rotor inertia about the spin axis I_w [kg m²] (speed = momentum / I_w).
  double rotor_inertia_kgm2{0.7259e-4};
  /// First-order torque lag τw [s] of the wheel (eq. 5); used by the emulator.
  double time_constant_s{0.1};
  /// Speed-mode wheels: time constant of the wheel's own speed loop [s] (emulator).
  double speed_loop_time_constant_s{0.2};
  /// Largest speed the wheel reaches [rad/s]; speed references are clamped to it.
  double max_speed_radps{2.0e6};
};

/// Reads a profile file. Keys (mapping `wheel_profile`): name, mode (torque|speed),
/// torque_limit_nm (0 < x <= 3), rotor_inertia_kgm2 (> 0), time_constant_s (> 0),
/// speed_loop_time_constant_s (> 0, optional), max_speed_radps (> 0, <= 2e6, optional).
/// Throws adcs::config::ConfigError naming the file, the key and what was expected.
WheelProfile LoadWheelProfile(const std::string& path);

/// "torque" / "speed".
const char* ToString(WheelMode mode);

}  // namespace adcs::wheel
