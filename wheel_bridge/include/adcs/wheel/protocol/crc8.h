#pragma once
/// @file
/// CRC-8 SAE J1850 (polynomial 0x1D, initial value 0xFF, final XOR 0xFF, not reflected), the
/// checksum every wheel frame carries in byte 7. Check value: Crc8J1850("123456789") = 0x4B.

#include <array>
#include <cstdint>
#include <span>

namespace adcs::wheel {

namespace detail {
/// The 256-entry lookup table of polynomial 0x1D, built at compile time.
constexpr std::array<std::uint8_t, 256> MakeCrc8J1850Table() {
  std::array<std::uint8_t, 256> table{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned crc = i;
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x80U) != 0 ? ((crc << 1) ^ 0x1DU) : (crc << 1);
    }
    table[i] = static_cast<std::uint8_t>(crc & 0xFFU);
  }
  return table;
}
inline constexpr std::array<std::uint8_t, 256> kCrc8J1850Table = MakeCrc8J1850Table();
}  // namespace detail

/// Continues a CRC-8 SAE J1850 computation: `state` is the running register (start with 0xFF),
/// the result is the register after `bytes`; apply the final XOR (0xFF) once at the end.
constexpr std::uint8_t Crc8J1850Update(std::uint8_t state, std::span<const std::uint8_t> bytes) {
  for (const std::uint8_t b : bytes) {
    state = detail::kCrc8J1850Table[static_cast<std::uint8_t>(state ^ b)];
  }
  return state;
}

/// CRC-8 SAE J1850 of `bytes` (initial 0xFF, final XOR 0xFF).
constexpr std::uint8_t Crc8J1850(std::span<const std::uint8_t> bytes) {
  return static_cast<std::uint8_t>(Crc8J1850Update(0xFF, bytes) ^ 0xFFU);
}

}  // namespace adcs::wheel
