#include "adcs/dds/received.h"

namespace adcs::dds {

Stamp StampOf(const adcs::msg::SourceStamp& s) noexcept { return {s.seq(), s.mono_ns(), s.real_ns()}; }

ReceivedTorqueCommand TorqueCommandOf(const adcs::msg::WheelTorqueCommand& s, std::int64_t rx_mono_ns) noexcept {
  ReceivedTorqueCommand c;
  c.wheel_torque_cmd_nm = s.wheel_torque_cmd_nm();
  c.stamp = StampOf(s.stamp());
  c.rx_mono_ns = rx_mono_ns;
  c.answers = StampOf(s.answers());
  c.rate_seq = s.rate_seq();
  c.answers_rx_mono_ns = s.answers_rx_mono_ns();
  c.sliding_variable = s.sliding_variable();
  c.safe_mode = s.safe_mode();
  return c;
}

}  // namespace adcs::dds
