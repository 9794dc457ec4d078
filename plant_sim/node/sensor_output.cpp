#include "sensor_output.h"

#include <cmath>
#include <limits>

#include "adcs/common/wheel_model.h"
#include "adcs/rt/clock.h"

namespace adcs::plant_node {

SensorOutput::SensorOutput(dds::Participant& participant, const std::string& writer_profile,
                           std::uint32_t satellite_id, const plant::PlantParams& params,
                           bool with_sensor_set, std::vector<plant::SensorFault> faults)
    : params_(params),
      attitude_writer_(participant, idl::kAttitudeTopic, writer_profile),
      rate_writer_(participant, idl::kBodyRateTopic, writer_profile),
      wheel_writer_(participant, idl::kWheelTelemetryTopic, writer_profile),
      receipt_writer_(participant, idl::kCommandReceiptTopic, writer_profile),
      faults_(std::move(faults)) {
  if (with_sensor_set) {
    set_writer_ = std::make_unique<dds::Writer<adcs::msg::SensorSetPubSubType>>(
        participant, idl::kSensorSetTopic, writer_profile);
  }
  set_.satellite_id(satellite_id);
  attitude_.satellite_id(satellite_id);
  rate_.satellite_id(satellite_id);
  wheels_.satellite_id(satellite_id);
  receipt_.satellite_id(satellite_id);
}

void SensorOutput::PublishReceipt(const ReceivedTorqueCommand& c) noexcept {
  const auto put = [](adcs::msg::SourceStamp& to, const Stamp& from) {
    to.seq(from.seq);
    to.mono_ns(from.mono_ns);
    to.real_ns(from.real_ns);
  };
  // The real-time instant of arrival, from the monotonic one: both clocks read now.
  const std::int64_t now_ns = rt::NowNs();
  put(receipt_.stamp(), {receipt_.stamp().seq() + 1, c.rx_mono_ns,
                         rt::RealNowNs() - (now_ns - c.rx_mono_ns)});
  put(receipt_.command(), c.stamp);
  put(receipt_.answers(), c.answers);
  receipt_.answers_rx_mono_ns(c.answers_rx_mono_ns);
  receipt_writer_.Write(receipt_);
}

std::int64_t SensorOutput::Publish(std::uint64_t seq, double t_s, const plant::PlantState& state,
                                   const WheelFlags& flags) noexcept {
  const std::int64_t mono_ns = rt::NowNs();
  const std::int64_t real_ns = rt::RealNowNs();
  for (auto* stamp : {&set_.stamp(), &attitude_.stamp(), &rate_.stamp(), &wheels_.stamp()}) {
    stamp->seq(seq);
    stamp->mono_ns(mono_ns);
    stamp->real_ns(real_ns);
  }
  const plant::SensorSample measured = faults_.Apply(t_s, state.q_IB(), state.w_IB_B());
  if (measured.attitude_invalid) invalid_attitude_seq_[seq % kInvalidWindow] = seq;
  if (measured.rate_invalid) invalid_rate_seq_[seq % kInvalidWindow] = seq;
  if (set_writer_) {
    set_.sim_time_s(t_s);
    for (std::size_t i = 0; i < 4; ++i) set_.q_IB()[i] = measured.q_IB(static_cast<Eigen::Index>(i));
    for (std::size_t i = 0; i < 3; ++i) {
      set_.w_IB_B()[i] = measured.w_IB_B(static_cast<Eigen::Index>(i));
      set_.h_w_B()[i] = state.h_w_B()(static_cast<Eigen::Index>(i));
    }
    set_writer_->Write(set_);
  }
  attitude_.sim_time_s(t_s);
  rate_.sim_time_s(t_s);
  wheels_.sim_time_s(t_s);
  for (std::size_t i = 0; i < 4; ++i) attitude_.q_IB()[i] = measured.q_IB(static_cast<Eigen::Index>(i));
  for (std::size_t i = 0; i < 3; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    rate_.w_IB_B()[i] = measured.w_IB_B(k);
    auto& w = wheels_.wheels()[i];
    w.momentum_nms(state.h_w_B()(k));
    w.speed_radps(adcs::WheelSpeed(state.h_w_B()(k), params_.wheel_rotor_inertia_kgm2));
    w.applied_torque_nm(state.hdot_w_B()(k));
    w.temperature_c(std::numeric_limits<double>::quiet_NaN());  // not modelled
    w.status(adcs::msg::WHEEL_STATUS_ENABLED |
             (flags.saturated[i] ? adcs::msg::WHEEL_STATUS_SATURATED : 0U) |
             (flags.safe ? adcs::msg::WHEEL_STATUS_SAFE : 0U));
    w.faults(flags.safe ? adcs::msg::WHEEL_FAULT_TIMEOUT : 0U);
    w.commands_rx(flags.commands_rx);
    w.telemetry_tx(seq);
    w.errors(0);
  }
  // In lockstep the three topics are for observers only: skip them while nobody listens.
  const auto wanted = [this](const auto& writer) { return !set_writer_ || writer.matched() > 0; };
  if (wanted(wheel_writer_)) wheel_writer_.Write(wheels_);
  if (wanted(rate_writer_) && measured.rate_published) rate_writer_.Write(rate_);
  if (wanted(attitude_writer_) && measured.attitude_published) attitude_writer_.Write(attitude_);
  return mono_ns;
}

bool SensorOutput::Invalid(std::uint64_t attitude_seq, std::uint64_t rate_seq) const noexcept {
  return (attitude_seq != 0 && invalid_attitude_seq_[attitude_seq % kInvalidWindow] == attitude_seq) ||
         (rate_seq != 0 && invalid_rate_seq_[rate_seq % kInvalidWindow] == rate_seq);
}

bool SensorOutput::ControllerMatched() const {
  if (set_writer_) return set_writer_->matched() > 0;
  return attitude_writer_.matched() > 0 && rate_writer_.matched() > 0 && wheel_writer_.matched() > 0;
}

bool SensorOutput::ReadersMatched(int count, bool with_wheels) const {
  return attitude_writer_.matched() >= count && rate_writer_.matched() >= count &&
         (!with_wheels || wheel_writer_.matched() >= count);
}

int SensorOutput::SetReadersMatched() const { return set_writer_ ? set_writer_->matched() : 0; }

std::uint64_t SensorOutput::deadline_misses() const {
  return attitude_writer_.offered_deadline_misses() + rate_writer_.offered_deadline_misses() +
         wheel_writer_.offered_deadline_misses() +
         (set_writer_ ? set_writer_->offered_deadline_misses() : 0);
}

}  // namespace adcs::plant_node
