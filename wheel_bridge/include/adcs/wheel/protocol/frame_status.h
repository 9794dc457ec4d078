#pragma once
/// @file
/// Why a received frame was accepted or rejected. Every rejection is counted by the receiver.

#include <cstdint>
#include <string_view>

namespace adcs::wheel {

/// Result of checking one received CAN frame.
enum class FrameStatus : std::uint8_t {
  kOk = 0,
  kUnknownId,         ///< Id not in the table for this receiver (or extended/remote frame).
  kWrongLength,       ///< DLC differs from the table.
  kBadCrc,            ///< Byte 7 does not match CRC-8 J1850 over id and bytes 0..6.
  kRepeatedCounter,   ///< Same counter as the last accepted frame of this id.
  kStaleCounter,      ///< Counter older than the last accepted one.
  kOutOfRange,        ///< A signal's raw value lies outside the table's [min, max].
};

/// Number of FrameStatus values (for counter arrays indexed by status).
inline constexpr int kFrameStatusCount = 7;

/// Short lower-case name of a status, for logs ("bad_crc").
constexpr std::string_view ToString(FrameStatus s) {
  switch (s) {
    case FrameStatus::kOk: return "ok";
    case FrameStatus::kUnknownId: return "unknown_id";
    case FrameStatus::kWrongLength: return "wrong_length";
    case FrameStatus::kBadCrc: return "bad_crc";
    case FrameStatus::kRepeatedCounter: return "repeated_counter";
    case FrameStatus::kStaleCounter: return "stale_counter";
    case FrameStatus::kOutOfRange: return "out_of_range";
  }
  return "invalid";
}

}  // namespace adcs::wheel
