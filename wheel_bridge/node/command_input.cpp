#include "command_input.h"

namespace adcs::wheel {

CommandInput::CommandInput(dds::Participant& participant, const std::string& reader_profile,
                           std::uint32_t satellite_id, rt::LoopWakeup& wakeup)
    : satellite_id_(satellite_id),
      wakeup_(wakeup),
      reader_(participant, idl::kWheelTorqueCommandTopic, reader_profile,
              [this](const adcs::msg::WheelTorqueCommand& s, const dds::fdds::SampleInfo& info,
                     std::int64_t rx_ns) {
                if (!dds::Admit(s, info, satellite_id_, gate_, faults_)) return;
                ReceivedTorqueCommand c{};
                c.seq = s.stamp().seq();
                c.source_mono_ns = s.stamp().mono_ns();
                c.source_real_ns = s.stamp().real_ns();
                c.rx_mono_ns = rx_ns;
                c.wheel_torque_cmd_nm = s.wheel_torque_cmd_nm();
                c.safe_mode = s.safe_mode();
                slot_.Store(c);
                wakeup_.Notify();
              }) {}

}  // namespace adcs::wheel
