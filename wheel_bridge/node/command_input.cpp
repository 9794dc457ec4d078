#include "command_input.h"

namespace adcs::wheel {

CommandInput::CommandInput(dds::Participant& participant, const std::string& reader_profile,
                           std::uint32_t satellite_id)
    : satellite_id_(satellite_id),
      reader_(participant, idl::kWheelTorqueCommandTopic, reader_profile,
              [this](const adcs::msg::WheelTorqueCommand& s, const dds::fdds::SampleInfo& info,
                     std::int64_t rx_ns) {
                // Content first, then the sequence gate: a rejected sample never advances it.
                dds::SampleFault fault = dds::CheckContent(s, satellite_id_);
                if (fault == dds::SampleFault::kNone) {
                  fault = gate_.Accept(s.stamp().seq(), info.publication_handle);
                }
                if (fault != dds::SampleFault::kNone) {
                  faults_.Count(fault);
                  return;
                }
                ReceivedTorqueCommand c{};
                c.seq = s.stamp().seq();
                c.source_mono_ns = s.stamp().mono_ns();
                c.source_real_ns = s.stamp().real_ns();
                c.rx_mono_ns = rx_ns;
                c.wheel_torque_cmd_nm = s.wheel_torque_cmd_nm();
                c.safe_mode = s.safe_mode();
                slot_.Store(c);
              }) {}

}  // namespace adcs::wheel
