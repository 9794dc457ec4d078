#pragma once
/// @file
/// Generic packing of one table signal (signal_spec.h) into an 8-byte payload and back. Pure;
/// no allocation. The message codecs (codec.h) are built from these.

#include <cstdint>
#include <span>

#include "adcs/wheel/protocol/signal_spec.h"

namespace adcs::wheel {

/// The payload as a little-endian 64-bit word (byte 0 = bits 0..7).
std::uint64_t PayloadWord(std::span<const std::uint8_t, 8> data) noexcept;
/// Writes a 64-bit word back to the payload, little endian.
void StoreWord(std::uint64_t word, std::span<std::uint8_t, 8> data) noexcept;

/// The raw value of `spec` in `word`, sign-extended when the signal is signed.
std::int64_t ExtractRaw(std::uint64_t word, const SignalSpec& spec) noexcept;
/// `word` with the bits of `spec` replaced by `raw` (truncated to the signal's length).
std::uint64_t InsertRaw(std::uint64_t word, const SignalSpec& spec, std::int64_t raw) noexcept;

/// Smallest and largest valid raw value: the raw images of spec.min and spec.max.
std::int64_t MinRaw(const SignalSpec& spec) noexcept;
std::int64_t MaxRaw(const SignalSpec& spec) noexcept;

/// Physical value of a raw value: raw * scale + offset.
double ToPhysical(const SignalSpec& spec, std::int64_t raw) noexcept;
/// Raw value of a physical value, rounded to the nearest step and saturated to [min, max];
/// NaN gives the raw value of 0 (clamped into the range), the fail-safe value.
std::int64_t ToRaw(const SignalSpec& spec, double physical) noexcept;
/// True when raw lies in [MinRaw, MaxRaw].
bool InRange(const SignalSpec& spec, std::int64_t raw) noexcept;

}  // namespace adcs::wheel
