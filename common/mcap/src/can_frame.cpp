#include "adcs/mcap/can_frame.h"

#include <cstdio>

namespace adcs::mcap {

std::array<std::uint8_t, kCanPayloadBytes> EncodeCanFrame(const CanFrame& frame) {
  std::array<std::uint8_t, kCanPayloadBytes> out{};
  for (std::size_t i = 0; i < 4; ++i) out[i] = static_cast<std::uint8_t>(frame.can_id >> (8 * i));
  out[4] = frame.dlc;
  for (std::size_t i = 0; i < 8; ++i) out[5 + i] = i < frame.dlc ? frame.data[i] : 0;
  return out;
}

std::optional<CanFrame> DecodeCanFrame(std::span<const std::uint8_t> payload) {
  if (payload.size() != kCanPayloadBytes || payload[4] > 8) return std::nullopt;
  CanFrame f;
  for (std::size_t i = 0; i < 4; ++i) f.can_id |= static_cast<std::uint32_t>(payload[i]) << (8 * i);
  f.dlc = payload[4];
  for (std::size_t i = 0; i < 8; ++i) f.data[i] = payload[5 + i];
  return f;
}

std::string CandumpLine(std::uint64_t log_time_ns, const std::string& ifname,
                        const CanFrame& frame) {
  // As can-utils' candump -L (lib.c, sprint_canframe): error frames and extended ids print 8 hex
  // digits, standard ids 3; RTR frames "R" and the length when it is not zero.
  char id[16];
  if ((frame.can_id & kCanErrFlag) != 0) {
    std::snprintf(id, sizeof id, "%08X", frame.can_id & 0x3FFFFFFFU);
  } else if ((frame.can_id & kCanEffFlag) != 0) {
    std::snprintf(id, sizeof id, "%08X", frame.can_id & 0x1FFFFFFFU);
  } else {
    std::snprintf(id, sizeof id, "%03X", frame.can_id & 0x7FFU);
  }
  char stamp[48];
  std::snprintf(stamp, sizeof stamp, "(%llu.%06llu) ",
                static_cast<unsigned long long>(log_time_ns / 1000000000ULL),
                static_cast<unsigned long long>((log_time_ns % 1000000000ULL) / 1000ULL));
  std::string line = stamp + ifname + " " + id + "#";
  if ((frame.can_id & kCanRtrFlag) != 0 && (frame.can_id & kCanErrFlag) == 0) {
    line += 'R';
    if (frame.dlc > 0) line += static_cast<char>('0' + frame.dlc);
    return line;
  }
  static constexpr char kHex[] = "0123456789ABCDEF";
  for (std::size_t i = 0; i < frame.dlc && i < 8; ++i) {
    line += kHex[frame.data[i] >> 4];
    line += kHex[frame.data[i] & 0xF];
  }
  return line;
}

}  // namespace adcs::mcap
