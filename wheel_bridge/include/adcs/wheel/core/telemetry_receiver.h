#pragma once
/// @file
/// Turns received telemetry frames into a WheelTelemetrySet: decode (id, length, CRC, range),
/// then the per-id rolling-counter check; every rejected frame is counted by reason and never
/// reaches the telemetry. A wheel whose motion frames stop for longer than the timeout is
/// marked not fresh and its counter trackers are reset (a restarted wheel is accepted again).
/// Pure apart from the caller-supplied time; no allocation.

#include <array>
#include <cstdint>

#include "adcs/wheel/can/can_io.h"
#include "adcs/wheel/core/wheel_telemetry.h"
#include "adcs/wheel/protocol/counter_tracker.h"

namespace adcs::wheel {

class TelemetryReceiver {
 public:
  /// @param rotor_inertia_kgm2  I_w [kg m²] > 0 (momentum = I_w · speed).
  /// @param timeout_ns          silence after which a wheel is not fresh [ns] > 0.
  TelemetryReceiver(double rotor_inertia_kgm2, std::int64_t timeout_ns) noexcept;

  /// One received data frame at now_ns (CLOCK_MONOTONIC). kOk when it updated the telemetry.
  FrameStatus OnFrame(const ReceivedFrame& rx, std::int64_t now_ns) noexcept;
  /// Marks wheels silent for longer than the timeout as not fresh.
  void CheckTimeouts(std::int64_t now_ns) noexcept;

  const WheelTelemetrySet& telemetry() const noexcept { return telemetry_; }

 private:
  FrameStatus Reject(FrameStatus status) noexcept;
  double rotor_inertia_kgm2_;
  std::int64_t timeout_ns_;
  std::array<CounterTracker, kWheelCount> motion_counters_{};
  std::array<CounterTracker, kWheelCount> health_counters_{};
  std::array<std::int64_t, kWheelCount> last_motion_ns_{};
  WheelTelemetrySet telemetry_{};
};

}  // namespace adcs::wheel
