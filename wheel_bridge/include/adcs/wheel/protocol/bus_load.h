#pragma once
/// @file
/// Classic CAN bus load of the wheel protocol. A standard (11-bit) data frame with n data bytes
/// has 47 + 8n bits including the 3-bit interframe space; bit stuffing (one bit after five
/// equal bits) applies to the 34 + 8n bits from SOF to the CRC, at most ⌊(34 + 8n − 1) / 4⌋
/// extra bits. Nominal = no stuffing; worst case = maximal stuffing.

#include <cstdint>

namespace adcs::wheel {

/// Bits on the wire of one standard data frame with `dlc` (0..8) bytes; worst_case adds the
/// maximal stuff bits.
constexpr int ClassicFrameBits(int dlc, bool worst_case) {
  const int unstuffed = 47 + 8 * dlc;
  const int stuffable = 34 + 8 * dlc;
  return unstuffed + (worst_case ? (stuffable - 1) / 4 : 0);
}

/// Load of the rig's traffic on a bus: three wheels, torque commands and motion frames at
/// rate_hz, health frames and the heartbeat at their table periods.
struct BusLoad {
  double frames_per_s{0.0};
  double nominal_bits_per_s{0.0};
  double worst_bits_per_s{0.0};
  double nominal_fraction{0.0};  ///< nominal bits/s / bitrate.
  double worst_fraction{0.0};
};

/// @param rate_hz      bridge command rate = wheel motion telemetry rate [Hz] > 0.
/// @param bitrate_bps  bus bit rate [bit/s] > 0 (1'000'000 for 1 Mbit/s).
BusLoad WheelBusLoad(double rate_hz, double bitrate_bps);

}  // namespace adcs::wheel
