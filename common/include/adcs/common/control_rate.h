#pragma once
/// @file
/// The one conversion from a control rate to its period: integer nanoseconds, as every loop
/// counts time, so that plant_sim, the controller, the bridge, the monitor and adcs_sim all
/// mean the same period by the same --rate-hz.

#include <cmath>
#include <cstdint>

namespace adcs {

/// The control period of `rate_hz` [ns], rounded to the nearest nanosecond (0 for rate <= 0).
inline std::int64_t ControlPeriodNs(double rate_hz) noexcept {
  return rate_hz > 0.0 ? static_cast<std::int64_t>(std::llround(1e9 / rate_hz)) : 0;
}

/// The same period in seconds, exactly ControlPeriodNs(rate_hz) * 1e-9.
inline double ControlPeriodS(double rate_hz) noexcept {
  return static_cast<double>(ControlPeriodNs(rate_hz)) * 1e-9;
}

}  // namespace adcs
