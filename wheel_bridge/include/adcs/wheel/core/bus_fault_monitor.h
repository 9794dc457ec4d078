#pragma once
/// @file
/// Bus health as seen from one CAN socket: error frames (CAN_ERR_*), bus-off, interface down,
/// full transmit queues, and recovery. Pure; fed with what the socket reports.
///
/// States (ISO 11898 fault confinement as the CAN controller reports it) and transitions:
///   kActive, kErrorPassive → kErrorWarning   on a controller error frame with RX/TX warning
///                                             (error counter >= 96) and no passive bit
///   kActive, kErrorWarning → kErrorPassive   on a controller error frame with RX/TX passive
///                                             (error counter >= 128)
///   kErrorWarning, kErrorPassive → kActive   on CAN_ERR_CRTL_ACTIVE or a restart
///   any → kBusOff             on CAN_ERR_BUSOFF
///   any → kDown               on a write or read reporting the interface down (ENETDOWN)
///   kBusOff → kActive         on CAN_ERR_RESTARTED or a valid received data frame
///   kDown → kActive           on a successful write or a received data frame
/// Each entry into kBusOff/kDown is counted once; each return to kActive from them is a
/// recovery.

#include <linux/can.h>

#include <cstdint>

#include "adcs/wheel/can/can_io.h"

namespace adcs::wheel {

enum class BusState : std::uint8_t { kActive, kErrorWarning, kErrorPassive, kBusOff, kDown };

/// "active", "error_warning", "error_passive", "bus_off", "down".
const char* ToString(BusState state);

struct BusFaultCounters {
  std::uint64_t error_frames{0};
  std::uint64_t bus_off{0};        ///< Entries into kBusOff.
  std::uint64_t down{0};           ///< Entries into kDown.
  std::uint64_t error_warning{0};  ///< Entries into kErrorWarning.
  std::uint64_t error_passive{0};  ///< Entries into kErrorPassive.
  std::uint64_t bus_errors{0};     ///< Protocol, ACK, transceiver, lost-arbitration, TX timeout.
  std::uint64_t restarts{0};       ///< CAN_ERR_RESTARTED frames.
  std::uint64_t recoveries{0};     ///< Returns to kActive from kBusOff or kDown.
  std::uint64_t tx_queue_full{0};  ///< ENOBUFS/EAGAIN: frame dropped, fresh one sent next cycle.
  std::uint64_t tx_down{0};        ///< ENETDOWN and alike: frame dropped, interface down.
  std::uint64_t tx_failed{0};      ///< Other write failures (frame dropped).
  /// Frames dropped on write, whatever the reason (never retried).
  std::uint64_t dropped_on_write() const noexcept { return tx_queue_full + tx_down + tx_failed; }
};

class BusFaultMonitor {
 public:
  void OnErrorFrame(const can_frame& frame) noexcept;
  void OnSend(SendStatus status) noexcept;
  /// Read results other than error frames (a valid data frame: call OnValidFrame too).
  void OnReceive(ReceiveStatus status) noexcept;
  /// A data frame arrived: the bus carries traffic.
  void OnValidFrame() noexcept;

  BusState state() const noexcept { return state_; }
  const BusFaultCounters& counters() const noexcept { return counters_; }

 private:
  void Enter(BusState next) noexcept;
  BusState state_{BusState::kActive};
  BusFaultCounters counters_{};
};

}  // namespace adcs::wheel
