#include "wheel_input.h"

namespace adcs::plant_node {

WheelInput::WheelInput(dds::Participant& participant, const std::string& topic,
                       const std::string& reader_profile, std::uint32_t satellite_id)
    : satellite_id_(satellite_id),
      faults_(topic),
      reader_(participant, topic, reader_profile,
              [this](const adcs::msg::WheelTelemetry& s, const dds::fdds::SampleInfo& info,
                     std::int64_t rx_ns) {
                if (!dds::Admit(s, info, satellite_id_, gate_, faults_)) return;
                MeasuredWheels m;
                m.rx_mono_ns = rx_ns;
                m.usable = true;
                m.answers_seq = s.answers().seq();
                for (std::size_t k = 0; k < 3; ++k) {
                  const adcs::msg::WheelState& w = s.wheels()[k];
                  m.applied_torque_nm[k] = w.applied_torque_nm();
                  m.momentum_nms[k] = w.momentum_nms();
                  if ((w.faults() & adcs::msg::WHEEL_FAULT_TIMEOUT) != 0U) m.usable = false;
                }
                slot_.Store(m);
              }) {}

std::optional<MeasuredWheels> WheelInput::WaitForAnswer(std::uint64_t seq,
                                                        std::chrono::milliseconds timeout,
                                                        const std::atomic<bool>& stop) {
  return slot_.WaitFor([seq](const MeasuredWheels& m) { return m.usable && m.answers_seq == seq; },
                       timeout, stop);
}

}  // namespace adcs::plant_node
