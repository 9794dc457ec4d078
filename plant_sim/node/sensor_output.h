#pragma once
/// @file
/// The plant's outputs: attitude, body rate and wheel telemetry from the true state (perfect
/// sensors), all three with the same seq and the same stamp (one measurement instant). In
/// lockstep also the SensorSet of that instant, written first: the controller waits for that
/// one sample only, the three topics are for observers (monitor).
/// Preallocated samples; Publish never allocates.

#include <array>
#include <cstdint>
#include <vector>
#include <memory>
#include <string>

#include "adcs/common/torque_command.h"
#include "adcs/dds/endpoints.h"
#include "adcs/idl/topics.h"
#include "adcs/plant/plant_params.h"
#include "adcs/plant/plant_state.h"
#include "adcs/plant/sensor_fault.h"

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
  /// @param faults  injected into what is published (the true state is not changed).
  SensorOutput(dds::Participant& participant, const std::string& writer_profile,
               std::uint32_t satellite_id, const plant::PlantParams& params, bool with_sensor_set,
               std::vector<plant::SensorFault> faults = {});

  /// Publishes the measurement `seq` (≥ 1) of state at plant time t_s [s]. Returns the
  /// CLOCK_MONOTONIC stamp it carries [ns].
  std::int64_t Publish(std::uint64_t seq, double t_s, const plant::PlantState& state,
                       const WheelFlags& flags) noexcept;

  /// Publishes the plant's receipt of command c (adcs/command_receipt: its round trip's four
  /// instants; the receipt's own stamp is c.rx_mono_ns, when it arrived here).
  void PublishReceipt(const ReceivedTorqueCommand& c) noexcept;

  /// The controller's readers matched: the sensor set's in lockstep, else all three topics'.
  bool ControllerMatched() const;
  /// Each of attitude, body rate and (with_wheels) wheel telemetry has at least `count`
  /// readers. An observer of the bus wheels reads the bridge's telemetry instead of ours.
  bool ReadersMatched(int count, bool with_wheels) const;
  /// Lockstep: readers of the sensor set (controllers and observers such as the recorder).
  int SetReadersMatched() const;
  std::uint64_t deadline_misses() const;
  /// Whether the attitude sample `attitude_seq` or the rate sample `rate_seq` was made invalid
  /// (NaN) by a fault: a command computed from them used bad data (0: not used). Only the
  /// newest kInvalidWindow seqs of each channel are remembered.
  bool Invalid(std::uint64_t attitude_seq, std::uint64_t rate_seq) const noexcept;
  const plant::SensorFaultInjector& faults() const { return faults_; }

 private:
  plant::PlantParams params_;
  dds::Writer<adcs::msg::AttitudePubSubType> attitude_writer_;
  dds::Writer<adcs::msg::BodyRatePubSubType> rate_writer_;
  dds::Writer<adcs::msg::WheelTelemetryPubSubType> wheel_writer_;
  std::unique_ptr<dds::Writer<adcs::msg::SensorSetPubSubType>> set_writer_;  // lockstep only
  dds::Writer<adcs::msg::CommandReceiptPubSubType> receipt_writer_;
  adcs::msg::CommandReceipt receipt_;
  adcs::msg::SensorSet set_;
  adcs::msg::Attitude attitude_;
  adcs::msg::BodyRate rate_;
  adcs::msg::WheelTelemetry wheels_;
  plant::SensorFaultInjector faults_;
  static constexpr std::size_t kInvalidWindow = 1024;
  // seq % window → seq, if that sample's channel was invalid
  std::array<std::uint64_t, kInvalidWindow> invalid_attitude_seq_{};
  std::array<std::uint64_t, kInvalidWindow> invalid_rate_seq_{};
};

}  // namespace adcs::plant_node
