#pragma once
/// @file
/// A stand-in plant inside the test binary: a real Fast DDS participant that publishes
/// attitude, body rate and wheel telemetry with content the test chooses (good or bad), and
/// records every wheel torque command it receives.

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "adcs/dds/endpoints.h"
#include "adcs/idl/topics.h"

namespace adcs::rigtest {

struct SeenCommand {
  std::uint64_t seq{0};
  std::uint64_t answers_seq{0};
  std::array<double, 3> wheel_torque_cmd_nm{};
  bool safe_mode{false};
  /// CLOCK_MONOTONIC when the test received it [ns].
  std::int64_t rx_mono_ns{0};
};

/// One measurement set the fake plant sends; the test edits it to make it bad.
struct SensorSet {
  adcs::msg::Attitude attitude;
  adcs::msg::BodyRate rate;
  adcs::msg::WheelTelemetry wheels;
  /// False: the body-rate topic stays silent for this set (a stream that stops).
  bool publish_rate{true};
};

class FakePlant {
 public:
  /// Participant on `domain` (UDPv4 loopback profile of deploy/qos/adcs_qos.xml).
  explicit FakePlant(std::uint32_t domain);
  ~FakePlant();

  /// Waits until the controller's readers and command writer matched ours.
  bool WaitForController(std::chrono::milliseconds timeout);

  /// A valid set for `seq` of satellite 1: Table 1's initial state (far from the reference,
  /// so the law commands a clearly non-zero torque).
  static SensorSet ValidSet(std::uint64_t seq);
  void Publish(SensorSet& set);
  /// Publishes one set per 10 ms for `duration`, seq from first_seq on, each edited by `edit`
  /// (may be empty). Returns the next seq.
  std::uint64_t Stream(std::uint64_t first_seq, std::chrono::milliseconds duration,
                       const std::function<void(SensorSet&)>& edit);

  std::vector<SeenCommand> Commands() const;
  void ClearCommands();

 private:
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<adcs::msg::AttitudePubSubType>> attitude_;
  std::unique_ptr<dds::Writer<adcs::msg::BodyRatePubSubType>> rate_;
  std::unique_ptr<dds::Writer<adcs::msg::WheelTelemetryPubSubType>> wheels_;
  mutable std::mutex mutex_;
  std::vector<SeenCommand> commands_;
  std::unique_ptr<dds::Reader<adcs::msg::WheelTorqueCommandPubSubType>> command_reader_;
};

/// Whether a command is (exactly) zero torque.
inline bool IsZero(const SeenCommand& c) {
  return c.wheel_torque_cmd_nm[0] == 0.0 && c.wheel_torque_cmd_nm[1] == 0.0 &&
         c.wheel_torque_cmd_nm[2] == 0.0;
}

}  // namespace adcs::rigtest
