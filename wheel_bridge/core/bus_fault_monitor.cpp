#include "adcs/wheel/core/bus_fault_monitor.h"

#include <linux/can/error.h>

namespace adcs::wheel {

const char* ToString(BusState state) {
  switch (state) {
    case BusState::kActive: return "active";
    case BusState::kErrorWarning: return "error_warning";
    case BusState::kErrorPassive: return "error_passive";
    case BusState::kBusOff: return "bus_off";
    case BusState::kDown: return "down";
  }
  return "invalid";
}

void BusFaultMonitor::Enter(BusState next) noexcept {
  if (next == state_) return;
  if (next == BusState::kBusOff) ++counters_.bus_off;
  if (next == BusState::kDown) ++counters_.down;
  if (next == BusState::kErrorWarning) ++counters_.error_warning;
  if (next == BusState::kErrorPassive) ++counters_.error_passive;
  if (next == BusState::kActive && (state_ == BusState::kBusOff || state_ == BusState::kDown)) {
    ++counters_.recoveries;
  }
  state_ = next;
}

void BusFaultMonitor::OnErrorFrame(const can_frame& frame) noexcept {
  ++counters_.error_frames;
  const canid_t err = frame.can_id & CAN_ERR_MASK;
  if ((err & (CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_PROT | CAN_ERR_TRX | CAN_ERR_ACK |
              CAN_ERR_BUSERROR)) != 0) {
    ++counters_.bus_errors;
  }
  if ((err & CAN_ERR_BUSOFF) != 0) {
    Enter(BusState::kBusOff);
    return;
  }
  if ((err & CAN_ERR_RESTARTED) != 0) {
    ++counters_.restarts;
    Enter(BusState::kActive);
    return;
  }
  if ((err & CAN_ERR_CRTL) != 0 && frame.len >= 2) {
    const std::uint8_t ctrl = frame.data[1];
    // Only the fault-confinement states move here: bus-off and down leave by their own events.
    const bool confinement = state_ == BusState::kActive || state_ == BusState::kErrorWarning ||
                             state_ == BusState::kErrorPassive;
    if (!confinement) return;
    if ((ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) {
      Enter(BusState::kErrorPassive);
    } else if ((ctrl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) {
      Enter(BusState::kErrorWarning);
    } else if (ctrl == CAN_ERR_CRTL_ACTIVE) {
      Enter(BusState::kActive);
    }
  }
}

void BusFaultMonitor::OnSend(SendStatus status) noexcept {
  switch (status) {
    case SendStatus::kSent:
      if (state_ == BusState::kDown) Enter(BusState::kActive);
      break;
    case SendStatus::kQueueFull: ++counters_.tx_queue_full; break;
    case SendStatus::kDown:
      ++counters_.tx_down;
      Enter(BusState::kDown);
      break;
    case SendStatus::kError: ++counters_.tx_failed; break;
  }
}

void BusFaultMonitor::OnReceive(ReceiveStatus status) noexcept {
  if (status == ReceiveStatus::kDown) Enter(BusState::kDown);
}

void BusFaultMonitor::OnValidFrame() noexcept {
  if (state_ == BusState::kBusOff || state_ == BusState::kDown) Enter(BusState::kActive);
}

}  // namespace adcs::wheel
