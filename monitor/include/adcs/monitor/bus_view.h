#pragma once
/// @file
/// The wheel CAN bus as the wheel telemetry reports it (WheelTelemetry.bus_state and the bus
/// totals, idl/wheel_telemetry.idl): the latest state and totals, how many telemetry samples
/// showed each state, and how often the state changed. Samples with BUS_STATE_NONE (model wheels,
/// no bus) are only counted. Fixed memory.

#include <array>
#include <cstdint>

#include "adcs/monitor/events.h"

namespace adcs::monitor {

/// WheelTelemetry.bus_state values (BUS_STATE_* in idl/wheel_telemetry.idl; monitor_node.cpp
/// checks at compile time that they agree).
enum class BusStateCode : std::uint32_t {
  kNone = 0, kErrorActive = 1, kErrorWarning = 2, kErrorPassive = 3, kBusOff = 4, kDown = 5
};
inline constexpr std::size_t kBusStateCount = 6;

/// "none", "error_active", "error_warning", "error_passive", "bus_off", "down"; "invalid" for a
/// value outside the table.
const char* BusStateLabel(std::uint32_t code) noexcept;

class BusView {
 public:
  void Observe(const SampleEvent& telemetry) noexcept;

  /// True once a sample from a bus (state other than none) arrived.
  bool seen() const noexcept { return seen_; }
  /// The state of the newest sample from a bus (kNone before any).
  std::uint32_t state() const noexcept { return state_; }
  /// Samples that showed a state (indexed by BusStateCode).
  std::uint64_t samples_in(BusStateCode code) const noexcept {
    return samples_[static_cast<std::size_t>(code)];
  }
  /// Samples with a state outside the table (counted, otherwise ignored).
  std::uint64_t invalid() const noexcept { return invalid_; }
  /// State changes between successive samples from a bus.
  std::uint64_t changes() const noexcept { return changes_; }
  /// The newest sample's totals (since its bridge started).
  const SampleEvent& last() const noexcept { return last_; }

 private:
  bool seen_{false};
  std::uint32_t state_{0};
  std::array<std::uint64_t, kBusStateCount> samples_{};
  std::uint64_t invalid_{0};
  std::uint64_t changes_{0};
  SampleEvent last_{};
};

}  // namespace adcs::monitor
