#pragma once
/// @file
/// The plant's outputs: attitude, body rate and wheel telemetry from the true state (perfect
/// sensors), all three with the same seq and the same stamp (one measurement instant). In
/// lockstep also the SensorSet of that instant, written first: the controller waits for that
/// one sample only, the three topics are for observers (monitor).
/// Preallocated samples; Publish never allocates.

#include <cstdint>
#include <memory>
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
  /// @param with_sensor_set  also publish adcs/sensor_set (lockstep).
  SensorOutput(dds::Participant& participant, const std::string& writer_profile,
               std::uint32_t satellite_id, const plant::PlantParams& params, bool with_sensor_set);

  /// Publishes the measurement `seq` (≥ 1) of state at plant time t_s [s]. Returns the
  /// CLOCK_MONOTONIC stamp it carries [ns].
  std::int64_t Publish(std::uint64_t seq, double t_s, const plant::PlantState& state,
                       const WheelFlags& flags) noexcept;

  /// The controller's readers matched: the sensor set's in lockstep, else all three topics'.
  bool ControllerMatched() const;
  /// Each of attitude, body rate and wheel telemetry has at least `count` readers.
  bool ReadersMatched(int count) const;
  std::uint64_t deadline_misses() const;

 private:
  plant::PlantParams params_;
  dds::Writer<adcs::msg::AttitudePubSubType> attitude_writer_;
  dds::Writer<adcs::msg::BodyRatePubSubType> rate_writer_;
  dds::Writer<adcs::msg::WheelTelemetryPubSubType> wheel_writer_;
  std::unique_ptr<dds::Writer<adcs::msg::SensorSetPubSubType>> set_writer_;  // lockstep only
  adcs::msg::SensorSet set_;
  adcs::msg::Attitude attitude_;
  adcs::msg::BodyRate rate_;
  adcs::msg::WheelTelemetry wheels_;
};

}  // namespace adcs::plant_node
