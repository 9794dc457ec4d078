#pragma once
/// @file
/// Pure codecs between the protocol's messages (messages.h) and classic CAN frames, following
/// signal_table.h. No bus, no state, no allocation: the counter is passed in and returned, and
/// counter sequence checks belong to CounterTracker (counter_tracker.h).
///
/// Encoders saturate each value to its table range and send NaN as 0 (the fail-safe value).
/// Decoders check, in this order: id (known to this receiver; standard data frame), length,
/// CRC, range of every signal; the first failure is the status and the value is left default.

#include <linux/can.h>

#include <cstdint>
#include <variant>

#include "adcs/wheel/protocol/frame_status.h"
#include "adcs/wheel/protocol/messages.h"
#include "adcs/wheel/protocol/signal_spec.h"

namespace adcs::wheel {

/// A decoded frame: its status, its rolling counter and (when status is kOk) its value.
template <class T>
struct Decoded {
  FrameStatus status{FrameStatus::kUnknownId};
  std::uint8_t counter{0};
  canid_t id{0};
  T value{};
  bool ok() const { return status == FrameStatus::kOk; }
};

/// What a wheel sends.
using Telemetry = std::variant<WheelMotion, WheelHealth>;
/// What the bridge sends.
using Command = std::variant<TorqueCommand, SpeedCommand, BridgeHeartbeat>;

/// Encoders: the frame for wheel `wheel` (0..kWheelCount-1) with the given counter. A wheel
/// index out of range is a programming error (ADCS_DEMAND aborts); values are saturated.
can_frame EncodeTorqueCommand(const TorqueCommand& cmd, std::uint8_t counter) noexcept;
can_frame EncodeSpeedCommand(const SpeedCommand& cmd, std::uint8_t counter) noexcept;
can_frame EncodeBridgeHeartbeat(const BridgeHeartbeat& hb, std::uint8_t counter) noexcept;
can_frame EncodeWheelMotion(const WheelMotion& m, std::uint8_t counter) noexcept;
can_frame EncodeWheelHealth(const WheelHealth& h, std::uint8_t counter) noexcept;

/// Decodes a frame a wheel sent (WheelMotion or WheelHealth); any other id is kUnknownId.
Decoded<Telemetry> DecodeTelemetry(const can_frame& frame) noexcept;
/// Decodes a frame the bridge sent (commands, heartbeat); any other id is kUnknownId.
Decoded<Command> DecodeCommand(const can_frame& frame) noexcept;

/// The CRC byte a frame with this id and payload must carry (CRC-8 J1850 over the id as two
/// little-endian bytes, then data[0..6]).
std::uint8_t FrameCrc(canid_t id, const std::uint8_t (&data)[8]) noexcept;

/// The table entry of a standard id and the wheel index it addresses; nullptr when unknown.
const MessageSpec* FindMessage(canid_t id, std::uint8_t* instance) noexcept;

}  // namespace adcs::wheel
