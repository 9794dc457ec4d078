#pragma once
/// @file
/// The shape of one entry of the wheel CAN signal table (signal_table.h): where a signal sits in
/// an 8-byte classic CAN payload, how its raw integer maps to a physical value, and its valid
/// range. All signals are little endian (Intel, DBC `@1`): start_bit is the position of the
/// least significant bit, counting bit 0 as the LSB of byte 0.

#include <cstdint>
#include <span>
#include <string_view>

namespace adcs::wheel {

/// One signal: physical = raw * scale + offset; a received raw value outside [min, max]
/// (physical) is out of range and the frame is rejected.
struct SignalSpec {
  std::string_view name{};
  std::uint8_t start_bit{0};     ///< LSB position in the payload, 0..63.
  std::uint8_t length_bits{1};   ///< 1..32.
  bool is_signed{false};         ///< Two's complement raw value.
  double scale{1.0};             ///< Physical units per raw bit.
  double offset{0.0};            ///< Physical value of raw 0.
  double min{0.0};               ///< Smallest valid physical value.
  double max{0.0};               ///< Largest valid physical value.
  std::string_view unit{};       ///< DBC unit string ("" when dimensionless).
  std::string_view comment{};    ///< Meaning, for the DBC and wheel_bridge/README.md.
};

/// Which node sends a message. Wheels are nodes Wheel0..Wheel2.
enum class Sender : std::uint8_t { kBridge, kWheel };

/// One message type. Wheel messages exist once per wheel: wheel k uses id base_id + k.
struct MessageSpec {
  std::string_view name{};
  std::uint32_t base_id{0};       ///< 11-bit standard id of instance 0.
  std::uint8_t instances{1};      ///< 1 (bridge heartbeat) or the number of wheels.
  std::uint8_t dlc{8};            ///< Payload length [bytes]; every message is 8.
  Sender sender{Sender::kBridge};
  std::uint32_t cycle_time_ms{0}; ///< Nominal period [ms] (DBC GenMsgCycleTime).
  std::span<const SignalSpec> signals{};
  std::string_view comment{};
};

}  // namespace adcs::wheel
