#include "sensor_inputs.h"

#include <algorithm>

#include "adcs/idl/topics.h"

namespace adcs::controller {
namespace {
constexpr const char* kReaderProfile = adcs::idl::qos::kRtSensorReader;
}  // namespace

SensorInputs::SensorInputs(dds::Participant& participant, std::uint32_t satellite_id)
    : satellite_id_(satellite_id),
      attitude_reader_(participant, idl::kAttitudeTopic, kReaderProfile,
                       [this](const adcs::msg::Attitude& s, const dds::fdds::SampleInfo& info,
                              std::int64_t rx_ns) {
                         if (!dds::Admit(s, info, satellite_id_, attitude_gate_, attitude_faults_)) {
                           return;
                         }
                         attitude_.Store(MeasuredOf(s, rx_ns, s.q_IB()));
                       }),
      rate_reader_(participant, idl::kBodyRateTopic, kReaderProfile,
                   [this](const adcs::msg::BodyRate& s, const dds::fdds::SampleInfo& info,
                          std::int64_t rx_ns) {
                     if (!dds::Admit(s, info, satellite_id_, rate_gate_, rate_faults_)) return;
                     rate_.Store(MeasuredOf(s, rx_ns, s.w_IB_B()));
                   }),
      wheel_reader_(participant, idl::kWheelTelemetryTopic, kReaderProfile,
                    [this](const adcs::msg::WheelTelemetry& s, const dds::fdds::SampleInfo& info,
                           std::int64_t rx_ns) {
                      if (!dds::Admit(s, info, satellite_id_, wheel_gate_, wheel_faults_)) return;
                      std::array<double, 3> h_w_B{};
                      for (std::size_t k = 0; k < 3; ++k) h_w_B[k] = s.wheels()[k].momentum_nms();
                      wheels_.Store(MeasuredOf(s, rx_ns, h_w_B));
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

}  // namespace adcs::controller
