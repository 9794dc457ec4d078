#include "sensor_inputs.h"

#include <algorithm>

namespace adcs::controller {
namespace {

// Content check, then the sequence gate (a rejected sample never advances the gate).
template <typename Sample>
bool Admit(const Sample& s, const dds::fdds::SampleInfo& info, std::uint32_t satellite_id,
           dds::SequenceGate& gate, dds::FaultCounters& faults) {
  dds::SampleFault fault = dds::CheckContent(s, satellite_id);
  if (fault == dds::SampleFault::kNone) fault = gate.Accept(s.stamp().seq(), info.publication_handle);
  if (fault == dds::SampleFault::kNone) return true;
  faults.Count(fault);
  return false;
}

template <std::size_t N, typename Sample>
Measured<N> StampOf(const Sample& s, std::int64_t rx_ns) {
  Measured<N> m;
  m.seq = s.stamp().seq();
  m.source_mono_ns = s.stamp().mono_ns();
  m.source_real_ns = s.stamp().real_ns();
  m.rx_mono_ns = rx_ns;
  return m;
}

}  // namespace

SensorInputs::SensorInputs(dds::Participant& participant, const std::string& reader_profile,
                           std::uint32_t satellite_id, OnAccepted on_accepted)
    : satellite_id_(satellite_id),
      on_accepted_(std::move(on_accepted)),
      attitude_reader_(participant, idl::kAttitudeTopic, reader_profile,
                       [this](const adcs::msg::Attitude& s, const dds::fdds::SampleInfo& info,
                              std::int64_t rx_ns) {
                         if (!Admit(s, info, satellite_id_, attitude_gate_, attitude_faults_)) return;
                         MeasuredAttitude m = StampOf<4>(s, rx_ns);
                         m.values = s.q_IB();
                         attitude_.Store(m);
                         if (on_accepted_) on_accepted_();
                       }),
      rate_reader_(participant, idl::kBodyRateTopic, reader_profile,
                   [this](const adcs::msg::BodyRate& s, const dds::fdds::SampleInfo& info,
                          std::int64_t rx_ns) {
                     if (!Admit(s, info, satellite_id_, rate_gate_, rate_faults_)) return;
                     MeasuredRate m = StampOf<3>(s, rx_ns);
                     m.values = s.w_IB_B();
                     rate_.Store(m);
                     if (on_accepted_) on_accepted_();
                   }),
      wheel_reader_(participant, idl::kWheelTelemetryTopic, reader_profile,
                    [this](const adcs::msg::WheelTelemetry& s, const dds::fdds::SampleInfo& info,
                           std::int64_t rx_ns) {
                      if (!Admit(s, info, satellite_id_, wheel_gate_, wheel_faults_)) return;
                      MeasuredWheels m = StampOf<3>(s, rx_ns);
                      for (std::size_t k = 0; k < 3; ++k) m.values[k] = s.wheels()[k].momentum_nms();
                      wheels_.Store(m);
                      if (on_accepted_) on_accepted_();
                    }) {
  deadline_ns_ = std::min({attitude_reader_.deadline_ns(), rate_reader_.deadline_ns(),
                           wheel_reader_.deadline_ns()});
}

bool SensorInputs::AllMatched() const {
  return attitude_reader_.matched() > 0 && rate_reader_.matched() > 0 && wheel_reader_.matched() > 0;
}

std::string SensorInputs::MatchSummary() const {
  return "attitude " + std::to_string(attitude_reader_.matched()) + ", body rate " +
         std::to_string(rate_reader_.matched()) + ", wheel telemetry " +
         std::to_string(wheel_reader_.matched());
}

std::uint64_t SensorInputs::deadline_misses() const {
  return attitude_reader_.deadline_misses() + rate_reader_.deadline_misses() +
         wheel_reader_.deadline_misses();
}

std::uint64_t SensorInputs::rejected() const {
  return attitude_faults_.total() + rate_faults_.total() + wheel_faults_.total();
}

}  // namespace adcs::controller
