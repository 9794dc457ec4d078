#include "lockstep_input.h"

namespace adcs::controller {

MeasuredSet SetOf(const adcs::msg::SensorSet& s, std::int64_t rx_ns) {
  return {MeasuredOf(s, rx_ns, s.q_IB()), MeasuredOf(s, rx_ns, s.w_IB_B()),
          MeasuredOf(s, rx_ns, s.h_w_B())};
}

LockstepInput::LockstepInput(dds::Participant& participant, std::uint32_t satellite_id, OnSet on_set)
    : input_(participant, idl::kSensorSetTopic, adcs::idl::qos::kLockstepReader, satellite_id,
             &SetOf, std::move(on_set)) {}

std::string LockstepInput::MatchSummary() const {
  return "sensor set " + std::to_string(input_.matched());
}

}  // namespace adcs::controller
