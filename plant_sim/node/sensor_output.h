#pragma once
/// @file
/// The plant's outputs: attitude, body rate and wheel telemetry from the true state (perfect
/// sensors), all three with the same seq and the same stamp (one measurement instant).
/// Preallocated samples; Publish never allocates.

#include <cstdint>
#include <string>

#include "adcs/dds/endpoints.h"
#include "adcs/idl/topics.h"
#include "adcs/plant/plant_params.h"
#include "adcs/plant/plant_state.h"

namespace adcs::plant_node {

/// Per-wheel flags the plant reports alongside the state.
struct WheelFlags {
  bool safe{false};                    ///< zero torque applied: command stale or missing
  std::array<bool, 3> saturated{};     ///< command beyond the torque limit
  std::uint64_t commands_rx{0};
};

class SensorOutput {
 public:
  SensorOutput(dds::Participant& participant, const std::string& writer_profile,
               std::uint32_t satellite_id, const plant::PlantParams& params);

  /// Publishes the measurement `seq` (≥ 1) of state at plant time t_s [s]. Returns the
  /// CLOCK_MONOTONIC stamp it carries [ns].
  std::int64_t Publish(std::uint64_t seq, double t_s, const plant::PlantState& state,
                       const WheelFlags& flags) noexcept;

  /// Readers matched on all three topics.
  bool AllMatched() const;
  std::uint64_t deadline_misses() const;

 private:
  plant::PlantParams params_;
  dds::Writer<adcs::msg::AttitudePubSubType> attitude_writer_;
  dds::Writer<adcs::msg::BodyRatePubSubType> rate_writer_;
  dds::Writer<adcs::msg::WheelTelemetryPubSubType> wheel_writer_;
  adcs::msg::Attitude attitude_;
  adcs::msg::BodyRate rate_;
  adcs::msg::WheelTelemetry wheels_;
};

}  // namespace adcs::plant_node
