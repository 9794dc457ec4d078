#pragma once
/// @file
/// The UDP or TCP checksum of an Ethernet frame whose sender left it to the hardware: frames
/// read from a veth with AF_PACKET often carry CHECKSUM_PARTIAL (PACKET_AUXDATA's
/// TP_STATUS_CSUMNOTREADY), and the receiver of such a frame sent on as it is would drop it.

#include <cstdint>
#include <span>

namespace adcs::linkemu {

/// Computes and writes the UDP or TCP checksum of an untagged IPv4 (unfragmented) or IPv6 (no
/// extension header) frame. Returns false, changing nothing, for any other frame or one whose
/// lengths do not fit.
bool FillTransportChecksum(std::span<std::uint8_t> frame) noexcept;

}  // namespace adcs::linkemu
