#include "measured_wheels.h"

namespace adcs::plant_node {

MeasuredWheels MeasuredWheelsOf(const adcs::msg::WheelTelemetry& s, std::int64_t rx_mono_ns) noexcept {
  MeasuredWheels m;
  m.rx_mono_ns = rx_mono_ns;
  m.usable = true;
  m.answers_seq = s.answers().seq();
  for (std::size_t k = 0; k < 3; ++k) {
    const adcs::msg::WheelState& w = s.wheels()[k];
    m.applied_torque_nm[k] = w.applied_torque_nm();
    m.momentum_nms[k] = w.momentum_nms();
    if ((w.faults() & adcs::msg::WHEEL_FAULT_TIMEOUT) != 0U) m.usable = false;
  }
  return m;
}

}  // namespace adcs::plant_node
