#pragma once
// The payload of one CAN frame in an MCAP message (channels of message_encoding
// kCanMessageEncoding, schema id 0). 13 bytes, little-endian:
//   offset 0, 4 bytes: can_id as SocketCAN has it (bit 31 EFF, bit 30 RTR, bit 29 ERR flags;
//                      11-bit or 29-bit identifier below)
//   offset 4, 1 byte : dlc, 0..8 (classic CAN)
//   offset 5, 8 bytes: data; bytes past dlc are zero
// The message's log_time is the frame's receive time [ns since the Unix epoch]. The channel's
// metadata key "ifname" names the CAN interface (e.g. "vcan0"), as candump prints it.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace adcs::mcap {

inline constexpr char kCanMessageEncoding[] = "adcs.can_frame.v1";
inline constexpr char kCanIfnameKey[] = "ifname";
inline constexpr std::size_t kCanPayloadBytes = 13;

inline constexpr std::uint32_t kCanEffFlag = 0x80000000U;
inline constexpr std::uint32_t kCanRtrFlag = 0x40000000U;
inline constexpr std::uint32_t kCanErrFlag = 0x20000000U;

struct CanFrame {
  std::uint32_t can_id{};
  std::uint8_t dlc{};
  std::array<std::uint8_t, 8> data{};
};

std::array<std::uint8_t, kCanPayloadBytes> EncodeCanFrame(const CanFrame& frame);
// Empty when the payload is not 13 bytes or dlc > 8.
std::optional<CanFrame> DecodeCanFrame(std::span<const std::uint8_t> payload);
// One `candump -L` line without the newline: "(1436509052.249713) vcan0 123#DEADBEEF".
std::string CandumpLine(std::uint64_t log_time_ns, const std::string& ifname,
                        const CanFrame& frame);

}  // namespace adcs::mcap
