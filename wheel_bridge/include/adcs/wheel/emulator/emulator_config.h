#pragma once
/// @file
/// Configuration of the wheel emulator (deploy/wheels/emulator*.yaml), loaded and validated
/// once at start-up. Faults are injected from here, deterministically (every n-th frame within
/// a time window), so a test knows exactly what the bridge must see.

#include <array>
#include <limits>
#include <string>

#include "adcs/wheel/profile/wheel_profile.h"

namespace adcs::wheel {

/// Kinds of injectable faults. Each is configured under `faults.<name>`.
enum class FaultKind : int {
  kStuck = 0,  ///< Rotor locked: speed, momentum and torque 0; Stuck and Fault bits set.
  kDrop,       ///< Every n-th telemetry frame is not sent (counter gap at the bridge).
  kDelay,      ///< Every n-th telemetry frame is sent delay_s late (stale at the bridge).
  kBadCrc,     ///< Every n-th telemetry frame has its CRC byte inverted.
  kRepeat,     ///< Every n-th telemetry frame is sent twice (repeated counter).
  kSilence,    ///< No telemetry at all.
};
inline constexpr int kFaultKindCount = 6;
/// YAML names, indexed by FaultKind: stuck, drop, delay, bad_crc, repeat, silence.
inline constexpr std::array<const char*, kFaultKindCount> kFaultNames{
    "stuck", "drop", "delay", "bad_crc", "repeat", "silence"};

/// One fault: active for wheel `wheel` (-1: all) during [start_s, start_s + duration_s).
struct FaultConfig {
  bool enabled{false};
  int wheel{-1};
  double start_s{0.0};
  double duration_s{std::numeric_limits<double>::infinity()};
  int every_n{1};          ///< drop, delay, bad_crc, repeat: frames 0, n, 2n, ... of the wheel.
  double delay_s{0.005};   ///< delay only.
  bool ActiveFor(int wheel_index, double t_s) const {
    return enabled && (wheel < 0 || wheel == wheel_index) && t_s >= start_s &&
           t_s < start_s + duration_s;
  }
};

struct EmulatorConfig {
  std::string interface{"vcan0"};
  std::string profile_path{};             ///< Absolute, or relative to the config file.
  WheelProfile profile{};
  double step_s{0.001};                   ///< Physics and loop period [s].
  double motion_period_s{0.001};          ///< WheelMotion period [s] (>= step_s).
  double health_period_s{0.1};            ///< WheelHealth period [s].
  double command_timeout_s{0.1};          ///< Wheel watchdog: no command → hold [s].
  double temperature_degc{25.0};          ///< Reported motor temperature [°C].
  double torque_constant_nm_per_a{0.1};   ///< Current = torque / k_t [A].
  std::array<FaultConfig, kFaultKindCount> faults{};
  const FaultConfig& fault(FaultKind k) const { return faults[static_cast<std::size_t>(k)]; }
};

/// Reads the file (mapping `wheel_emulator`, optional mapping `faults`) and the profile it
/// names. Throws adcs::config::ConfigError naming the file, the key and what was expected.
EmulatorConfig LoadEmulatorConfig(const std::string& path);

}  // namespace adcs::wheel
