#include "adcs/idl/topics.h"
#include "adcs/monitor/probe_loop.h"

#include "adcs/rt/clock.h"

namespace adcs::monitor {

ProbeCycle::ProbeCycle(dds::Participant& participant, std::uint32_t satellite_id)
    : satellite_id_(satellite_id),
      attitude_(participant, idl::kAttitudeTopic, adcs::idl::qos::kRtSensorReader,
                [this](const adcs::msg::Attitude& s, const eprosima::fastdds::dds::SampleInfo&,
                       std::int64_t) {
                  if (s.satellite_id() != satellite_id_) return;
                  latest_.Store({s.stamp().seq(), s.stamp().mono_ns(), s.stamp().real_ns()});
                }),
      command_(participant, idl::kWheelTorqueCommandTopic, adcs::idl::qos::kRtCommandWriter) {
  sample_.satellite_id(satellite_id);
}

void ProbeCycle::Run() noexcept {
  adcs::msg::SourceStamp answers;  // seq 0: answers nothing yet
  if (const auto latest = latest_.Load()) {
    answers.seq(latest->seq);
    answers.mono_ns(latest->mono_ns);
    answers.real_ns(latest->real_ns);
  }
  adcs::msg::SourceStamp made;
  made.seq(++seq_);
  made.mono_ns(rt::NowNs());
  made.real_ns(rt::RealNowNs());
  sample_.stamp(made);
  sample_.answers(answers);
  command_.Write(sample_);
  ++commands_;
}

}  // namespace adcs::monitor
