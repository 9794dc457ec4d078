#include "adcs/wheel/protocol/signal_codec.h"

#include <algorithm>
#include <cmath>

namespace adcs::wheel {
namespace {
constexpr std::uint64_t Mask(const SignalSpec& spec) {
  return spec.length_bits >= 64 ? ~0ULL : ((1ULL << spec.length_bits) - 1ULL);
}
}  // namespace

std::uint64_t PayloadWord(std::span<const std::uint8_t, 8> data) noexcept {
  std::uint64_t word = 0;
  for (int i = 7; i >= 0; --i) {
    word = (word << 8) | data[static_cast<std::size_t>(i)];
  }
  return word;
}

void StoreWord(std::uint64_t word, std::span<std::uint8_t, 8> data) noexcept {
  for (std::size_t i = 0; i < 8; ++i) {
    data[i] = static_cast<std::uint8_t>((word >> (8 * i)) & 0xFFU);
  }
}

std::int64_t ExtractRaw(std::uint64_t word, const SignalSpec& spec) noexcept {
  const std::uint64_t bits = (word >> spec.start_bit) & Mask(spec);
  if (spec.is_signed && ((bits >> (spec.length_bits - 1)) & 1ULL) != 0) {
    return static_cast<std::int64_t>(bits | ~Mask(spec));  // sign-extend
  }
  return static_cast<std::int64_t>(bits);
}

std::uint64_t InsertRaw(std::uint64_t word, const SignalSpec& spec, std::int64_t raw) noexcept {
  const std::uint64_t field = (static_cast<std::uint64_t>(raw) & Mask(spec)) << spec.start_bit;
  return (word & ~(Mask(spec) << spec.start_bit)) | field;
}

std::int64_t MinRaw(const SignalSpec& spec) noexcept {
  return std::llround((spec.min - spec.offset) / spec.scale);
}

std::int64_t MaxRaw(const SignalSpec& spec) noexcept {
  return std::llround((spec.max - spec.offset) / spec.scale);
}

double ToPhysical(const SignalSpec& spec, std::int64_t raw) noexcept {
  return static_cast<double>(raw) * spec.scale + spec.offset;
}

std::int64_t ToRaw(const SignalSpec& spec, double physical) noexcept {
  const double value = std::isnan(physical) ? 0.0 : physical;
  const double clamped = std::clamp(value, spec.min, spec.max);
  const std::int64_t raw = std::llround((clamped - spec.offset) / spec.scale);
  return std::clamp(raw, MinRaw(spec), MaxRaw(spec));
}

bool InRange(const SignalSpec& spec, std::int64_t raw) noexcept {
  return raw >= MinRaw(spec) && raw <= MaxRaw(spec);
}

}  // namespace adcs::wheel
