#include "adcs/linkemu/frame_checksum.h"

#include <cstddef>

namespace adcs::linkemu {
namespace {

constexpr std::size_t kEthHeaderBytes = 14;
constexpr std::uint16_t kEtherTypeIpv4 = 0x0800;
constexpr std::uint16_t kEtherTypeIpv6 = 0x86DD;
constexpr std::uint8_t kProtoTcp = 6;
constexpr std::uint8_t kProtoUdp = 17;

std::uint16_t Be16(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint16_t>((b[at] << 8) | b[at + 1]);
}

// The one's-complement sum of big-endian 16-bit words (an odd last byte padded with zero).
std::uint32_t Sum(std::span<const std::uint8_t> b, std::uint32_t sum) {
  std::size_t i = 0;
  for (; i + 1 < b.size(); i += 2) sum += Be16(b, i);
  if (i < b.size()) sum += static_cast<std::uint32_t>(b[i]) << 8;
  return sum;
}

std::uint16_t Fold(std::uint32_t sum) {
  while (sum >> 16) sum = (sum & 0xFFFF) + (sum >> 16);
  return static_cast<std::uint16_t>(~sum & 0xFFFF);
}

// Writes the checksum of the segment at frame[l4, l4 + length) given its pseudo-header's sum.
bool Write(std::span<std::uint8_t> frame, std::size_t l4, std::size_t length, std::uint8_t proto,
           std::uint32_t pseudo) {
  const std::size_t field = proto == kProtoUdp ? 6 : 16;
  if (l4 + length > frame.size() || length < field + 2) return false;
  frame[l4 + field] = 0;
  frame[l4 + field + 1] = 0;
  std::uint16_t csum = Fold(Sum(frame.subspan(l4, length), pseudo));
  if (proto == kProtoUdp && csum == 0) csum = 0xFFFF;  // 0 means "no checksum" in UDP
  frame[l4 + field] = static_cast<std::uint8_t>(csum >> 8);
  frame[l4 + field + 1] = static_cast<std::uint8_t>(csum & 0xFF);
  return true;
}

}  // namespace

bool FillTransportChecksum(std::span<std::uint8_t> frame) noexcept {
  if (frame.size() < kEthHeaderBytes + 20) return false;
  const std::uint16_t type = Be16(frame, 12);
  const std::size_t ip = kEthHeaderBytes;
  if (type == kEtherTypeIpv4) {
    if ((frame[ip] >> 4) != 4) return false;
    const std::size_t header = static_cast<std::size_t>(frame[ip] & 0x0F) * 4;
    const std::size_t total = Be16(frame, ip + 2);
    const std::uint8_t proto = frame[ip + 9];
    const bool fragment = (Be16(frame, ip + 6) & 0x3FFF) != 0;  // MF or an offset
    if (header < 20 || total < header || fragment || (proto != kProtoUdp && proto != kProtoTcp)) {
      return false;
    }
    const std::size_t length = total - header;
    const std::uint32_t pseudo = Sum(frame.subspan(ip + 12, 8), proto + static_cast<std::uint32_t>(length));
    return Write(frame, ip + header, length, proto, pseudo);
  }
  if (type == kEtherTypeIpv6 && frame.size() >= ip + 40) {
    const std::size_t length = Be16(frame, ip + 4);
    const std::uint8_t proto = frame[ip + 6];
    if ((frame[ip] >> 4) != 6 || (proto != kProtoUdp && proto != kProtoTcp)) return false;
    const std::uint32_t pseudo = Sum(frame.subspan(ip + 8, 32), proto + static_cast<std::uint32_t>(length));
    return Write(frame, ip + 40, length, proto, pseudo);
  }
  return false;
}

}  // namespace adcs::linkemu
