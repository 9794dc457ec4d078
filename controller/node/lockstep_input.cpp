#include "lockstep_input.h"
#include "adcs/idl/topics.h"

namespace adcs::controller {

LockstepInput::LockstepInput(dds::Participant& participant, std::uint32_t satellite_id, OnSet on_set)
    : satellite_id_(satellite_id),
      on_set_(std::move(on_set)),
      reader_(participant, idl::kSensorSetTopic, adcs::idl::qos::kLockstepReader,
              [this](const adcs::msg::SensorSet& s, const dds::fdds::SampleInfo& info,
                     std::int64_t rx_ns) { OnSample(s, info, rx_ns); }) {}

void LockstepInput::OnSample(const adcs::msg::SensorSet& s, const dds::fdds::SampleInfo& info,
                             std::int64_t rx_ns) {
  if (!dds::Admit(s, info, satellite_id_, gate_, faults_)) return;
  on_set_(MeasuredOf(s, rx_ns, s.q_IB()), MeasuredOf(s, rx_ns, s.w_IB_B()),
          MeasuredOf(s, rx_ns, s.h_w_B()));
}

std::string LockstepInput::MatchSummary() const {
  return "sensor set " + std::to_string(reader_.matched());
}

}  // namespace adcs::controller
