#include "adcs/monitor/pattern_source.h"

#include <optional>

#include "adcs/rt/clock.h"

namespace adcs::monitor {

struct PatternSource::Writers {
  Writers(dds::Participant& p, const PatternOptions& o)
      : attitude(p, idl::kAttitudeTopic, o.sensor_profile, o.ownership_strength),
        body_rate(p, idl::kBodyRateTopic, o.sensor_profile, o.ownership_strength),
        telemetry(p, idl::kWheelTelemetryTopic, o.sensor_profile, o.ownership_strength) {
    if (o.with_commands) {
      command.emplace(p, idl::kWheelTorqueCommandTopic, o.command_profile, o.ownership_strength);
    }
  }
  dds::Writer<adcs::msg::AttitudePubSubType> attitude;
  dds::Writer<adcs::msg::BodyRatePubSubType> body_rate;
  dds::Writer<adcs::msg::WheelTelemetryPubSubType> telemetry;
  std::optional<dds::Writer<adcs::msg::WheelTorqueCommandPubSubType>> command;
  adcs::msg::Attitude attitude_sample;
  adcs::msg::BodyRate rate_sample;
  adcs::msg::WheelTelemetry telemetry_sample;
  adcs::msg::WheelTorqueCommand command_sample;
};

PatternSource::PatternSource(dds::Participant& participant, const PatternOptions& options)
    : options_(options), writers_(std::make_unique<Writers>(participant, options)) {
  writers_->attitude_sample.q_IB({0.0, 0.0, 0.0, 1.0});
}

PatternSource::~PatternSource() = default;

bool PatternSource::WaitForReaders(int readers, std::chrono::milliseconds timeout) const {
  Writers& w = *writers_;
  return w.attitude.WaitForMatch(readers, timeout) && w.body_rate.WaitForMatch(readers, timeout) &&
         w.telemetry.WaitForMatch(readers, timeout) &&
         (!w.command || w.command->WaitForMatch(readers, timeout));
}

bool PatternSource::Step() noexcept {
  ++seq_;
  if (options_.drop_every > 0 && seq_ % options_.drop_every == 0) {
    ++dropped_;
    return false;
  }
  adcs::msg::SourceStamp stamp;
  stamp.seq(seq_);
  stamp.mono_ns(rt::NowNs() - options_.stamp_delay_ns);
  stamp.real_ns(rt::RealNowNs() - options_.stamp_delay_ns);
  Writers& w = *writers_;
  w.attitude_sample.satellite_id(options_.satellite_id);
  w.attitude_sample.stamp(stamp);
  w.attitude.Write(w.attitude_sample);
  w.rate_sample.satellite_id(options_.satellite_id);
  w.rate_sample.stamp(stamp);
  w.body_rate.Write(w.rate_sample);
  adcs::msg::SourceStamp made;
  std::int64_t frame_tx_mono_ns = 0;
  if (w.command) {
    // A controller's answer to the attitude just written, made now (its own stamp).
    made.seq(seq_);
    made.mono_ns(rt::NowNs());
    made.real_ns(rt::RealNowNs());
    w.command_sample.satellite_id(options_.satellite_id);
    w.command_sample.stamp(made);
    w.command_sample.answers(stamp);
    w.command->Write(w.command_sample);
    frame_tx_mono_ns = rt::NowNs();  // stands for the bridge's CAN write of that command
  }
  // The wheels' answer: made after the command, with the same seq.
  adcs::msg::SourceStamp answered = stamp;
  answered.mono_ns(rt::NowNs() - options_.stamp_delay_ns);
  answered.real_ns(rt::RealNowNs() - options_.stamp_delay_ns);
  w.telemetry_sample.satellite_id(options_.satellite_id);
  w.telemetry_sample.stamp(answered);
  for (auto& wheel : w.telemetry_sample.wheels()) {
    wheel.commands_rx(seq_);
    wheel.answers_seq(made.seq());
  }
  // With commands: the wheels answer the command just written, on a healthy bus; without: model
  // wheels (answer nothing, no bus).
  w.telemetry_sample.answers(made);
  w.telemetry_sample.command_frame_tx_mono_ns(frame_tx_mono_ns);
  w.telemetry_sample.bus_state(w.command ? adcs::msg::BUS_STATE_ERROR_ACTIVE : adcs::msg::BUS_STATE_NONE);
  w.telemetry.Write(w.telemetry_sample);
  ++written_;
  return true;
}

}  // namespace adcs::monitor
