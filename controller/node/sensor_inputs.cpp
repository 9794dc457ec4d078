#include "sensor_inputs.h"

#include <algorithm>

#include "adcs/idl/topics.h"

namespace adcs::controller {
namespace {

constexpr const char* kReaderProfile = adcs::idl::qos::kRtSensorReader;

}  // namespace

MeasuredAttitude AttitudeOf(const adcs::msg::Attitude& s, std::int64_t rx_ns) {
  return MeasuredOf(s, rx_ns, s.q_IB());
}

MeasuredRate RateOf(const adcs::msg::BodyRate& s, std::int64_t rx_ns) {
  return MeasuredOf(s, rx_ns, s.w_IB_B());
}

MeasuredWheels WheelsOf(const adcs::msg::WheelTelemetry& s, std::int64_t rx_ns) {
  std::array<double, 3> h_w_B{};
  for (std::size_t k = 0; k < 3; ++k) h_w_B[k] = s.wheels()[k].momentum_nms();
  return MeasuredOf(s, rx_ns, h_w_B);
}

SensorInputs::SensorInputs(dds::Participant& participant, std::uint32_t satellite_id)
    : attitude_(participant, idl::kAttitudeTopic, kReaderProfile, satellite_id, &AttitudeOf),
      rate_(participant, idl::kBodyRateTopic, kReaderProfile, satellite_id, &RateOf),
      wheels_(participant, idl::kWheelTelemetryTopic, kReaderProfile, satellite_id, &WheelsOf) {}

bool SensorInputs::AllMatched() const {
  return attitude_.matched() > 0 && rate_.matched() > 0 && wheels_.matched() > 0;
}

std::string SensorInputs::MatchSummary() const {
  return "attitude " + std::to_string(attitude_.matched()) + ", body rate " +
         std::to_string(rate_.matched()) + ", wheel telemetry " + std::to_string(wheels_.matched());
}

std::uint64_t SensorInputs::deadline_misses() const {
  return attitude_.deadline_misses() + rate_.deadline_misses() + wheels_.deadline_misses();
}

std::uint64_t SensorInputs::foreign_deadline_misses() const {
  return attitude_.foreign_deadline_misses() + rate_.foreign_deadline_misses() +
         wheels_.foreign_deadline_misses();
}

std::int64_t SensorInputs::deadline_ns() const {
  return std::min({attitude_.deadline_ns(), rate_.deadline_ns(), wheels_.deadline_ns()});
}

}  // namespace adcs::controller
