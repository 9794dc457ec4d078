#include "adcs/monitor/bus_view.h"

namespace adcs::monitor {

const char* BusStateLabel(std::uint32_t code) noexcept {
  switch (static_cast<BusStateCode>(code)) {
    case BusStateCode::kNone: return "none";
    case BusStateCode::kErrorActive: return "error_active";
    case BusStateCode::kErrorWarning: return "error_warning";
    case BusStateCode::kErrorPassive: return "error_passive";
    case BusStateCode::kBusOff: return "bus_off";
    case BusStateCode::kDown: return "down";
  }
  return "invalid";
}

void BusView::Observe(const SampleEvent& telemetry) noexcept {
  if (telemetry.bus_state >= kBusStateCount) {
    ++invalid_;
    return;
  }
  ++samples_[telemetry.bus_state];
  if (telemetry.bus_state == static_cast<std::uint32_t>(BusStateCode::kNone)) return;
  if (seen_ && telemetry.bus_state != state_) ++changes_;
  seen_ = true;
  state_ = telemetry.bus_state;
  last_ = telemetry;
}

}  // namespace adcs::monitor
