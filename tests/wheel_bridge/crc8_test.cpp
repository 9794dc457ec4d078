#include "adcs/wheel/protocol/crc8.h"

#include <gtest/gtest.h>

#include <array>
#include <string_view>

namespace adcs::wheel {
namespace {

TEST(Crc8J1850Test, MatchesPublishedCheckValue) {
  // GIVEN the standard check input "123456789"
  constexpr std::string_view kCheck{"123456789"};
  std::array<std::uint8_t, 9> bytes{};
  for (std::size_t i = 0; i < kCheck.size(); ++i) bytes[i] = static_cast<std::uint8_t>(kCheck[i]);
  // WHEN its CRC-8 SAE J1850 is computed
  // THEN it is the catalogued check value 0x4B (reveng CRC-8/SAE-J1850)
  EXPECT_EQ(Crc8J1850(bytes), 0x4B);
}

TEST(Crc8J1850Test, SplitComputationEqualsWhole) {
  // GIVEN eight bytes WHEN the CRC is computed in two parts THEN it equals the one-shot CRC
  const std::array<std::uint8_t, 8> bytes{0x01, 0x23, 0x45, 0x67, 0x89, 0xAB, 0xCD, 0xEF};
  const std::uint8_t part = Crc8J1850Update(0xFF, std::span(bytes).first(3));
  const auto whole = static_cast<std::uint8_t>(Crc8J1850Update(part, std::span(bytes).last(5)) ^ 0xFF);
  EXPECT_EQ(whole, Crc8J1850(bytes));
}

TEST(Crc8J1850Test, DetectsEverySingleBitFlip) {
  // GIVEN a payload WHEN any one bit is flipped THEN the CRC changes
  std::array<std::uint8_t, 9> bytes{0x80, 0x01, 0x10, 0x27, 0x00, 0x00, 0x00, 0x05, 0x00};
  const std::uint8_t good = Crc8J1850(bytes);
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      bytes[i] = static_cast<std::uint8_t>(bytes[i] ^ (1U << bit));
      EXPECT_NE(Crc8J1850(bytes), good) << "byte " << i << " bit " << bit;
      bytes[i] = static_cast<std::uint8_t>(bytes[i] ^ (1U << bit));
    }
  }
}

}  // namespace
}  // namespace adcs::wheel
