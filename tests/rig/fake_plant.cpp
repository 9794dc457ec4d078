#include "fake_plant.h"

#include <thread>

#include "adcs/dds/qos_file.h"
#include "adcs/idl/topics.h"
#include "adcs/rt/clock.h"
#include "child_process.h"

namespace adcs::rigtest {

FakePlant::FakePlant(std::uint32_t domain) {
  dds::LoadQosFile(SourcePath("deploy/qos/adcs_qos.xml"));
  participant_ = std::make_unique<dds::Participant>(
      dds::ParticipantOptions{domain, adcs::idl::qos::kUdpLoopback, "fake_plant"});
  attitude_ = std::make_unique<dds::Writer<adcs::msg::AttitudePubSubType>>(
      *participant_, idl::kAttitudeTopic, adcs::idl::qos::kRtSensorWriter);
  rate_ = std::make_unique<dds::Writer<adcs::msg::BodyRatePubSubType>>(
      *participant_, idl::kBodyRateTopic, adcs::idl::qos::kRtSensorWriter);
  wheels_ = std::make_unique<dds::Writer<adcs::msg::WheelTelemetryPubSubType>>(
      *participant_, idl::kWheelTelemetryTopic, adcs::idl::qos::kRtSensorWriter);
  command_reader_ = std::make_unique<dds::Reader<adcs::msg::WheelTorqueCommandPubSubType>>(
      *participant_, idl::kWheelTorqueCommandTopic, adcs::idl::qos::kRtCommandReader,
      [this](const adcs::msg::WheelTorqueCommand& c, const dds::fdds::SampleInfo&, std::int64_t rx) {
        const std::lock_guard<std::mutex> lock(mutex_);
        commands_.push_back({c.stamp().seq(), c.answers().seq(), c.wheel_torque_cmd_nm(),
                             c.safe_mode(), rx});
      });
}

FakePlant::~FakePlant() {
  command_reader_.reset();
  wheels_.reset();
  rate_.reset();
  attitude_.reset();
  participant_.reset();
}

bool FakePlant::WaitForController(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (attitude_->matched() == 0 || rate_->matched() == 0 || wheels_->matched() == 0 ||
         command_reader_->matched() == 0) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

SensorSet FakePlant::ValidSet(std::uint64_t seq) {
  SensorSet s;
  const std::int64_t mono = rt::NowNs();
  const std::int64_t real = rt::RealNowNs();
  for (auto* stamp : {&s.attitude.stamp(), &s.rate.stamp(), &s.wheels.stamp()}) {
    stamp->seq(seq);
    stamp->mono_ns(mono);
    stamp->real_ns(real);
  }
  s.attitude.satellite_id(1);
  s.rate.satellite_id(1);
  s.wheels.satellite_id(1);
  s.attitude.q_IB({0.5, 0.5, 0.5, 0.5});
  s.rate.w_IB_B({0.02, -0.07, 0.05});
  for (auto& w : s.wheels.wheels()) {
    w.momentum_nms(0.0);
    w.speed_radps(0.0);
    w.applied_torque_nm(0.0);
  }
  return s;
}

void FakePlant::Publish(SensorSet& set) {
  wheels_->Write(set.wheels);
  if (set.publish_rate) rate_->Write(set.rate);
  attitude_->Write(set.attitude);
}

std::uint64_t FakePlant::Stream(std::uint64_t first_seq, std::chrono::milliseconds duration,
                                const std::function<void(SensorSet&)>& edit) {
  const auto end = std::chrono::steady_clock::now() + duration;
  std::uint64_t seq = first_seq;
  while (std::chrono::steady_clock::now() < end) {
    SensorSet set = ValidSet(seq++);
    if (edit) edit(set);
    Publish(set);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return seq;
}

std::vector<SeenCommand> FakePlant::Commands() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return commands_;
}

void FakePlant::ClearCommands() {
  const std::lock_guard<std::mutex> lock(mutex_);
  commands_.clear();
}

}  // namespace adcs::rigtest
