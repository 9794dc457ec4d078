#include "command_input.h"

namespace adcs::plant_node {

CommandInput::CommandInput(dds::Participant& participant, const std::string& reader_profile,
                           std::uint32_t satellite_id)
    : satellite_id_(satellite_id),
      reader_(participant, idl::kWheelTorqueCommandTopic, reader_profile,
              [this](const adcs::msg::WheelTorqueCommand& s, const dds::fdds::SampleInfo& info,
                     std::int64_t rx_ns) {
                if (!dds::Admit(s, info, satellite_id_, gate_, faults_)) return;
                ReceivedCommand c;
                c.seq = s.stamp().seq();
                c.answers_seq = s.answers().seq();
                c.answers_mono_ns = s.answers().mono_ns();
                c.rate_seq = s.rate_seq();
                c.rx_mono_ns = rx_ns;
                c.wheel_torque_cmd_nm = s.wheel_torque_cmd_nm();
                c.sliding_variable = s.sliding_variable();
                c.safe_mode = s.safe_mode();
                slot_.Store(c);
              }) {}

std::optional<ReceivedCommand> CommandInput::WaitForAnswer(std::uint64_t seq,
                                                           std::chrono::milliseconds timeout,
                                                           const std::atomic<bool>& stop) {
  return slot_.WaitFor([seq](const ReceivedCommand& c) { return c.answers_seq == seq; }, timeout,
                       stop);
}

}  // namespace adcs::plant_node
