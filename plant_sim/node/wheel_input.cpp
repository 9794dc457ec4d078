#include "wheel_input.h"

namespace adcs::plant_node {

WheelInput::WheelInput(dds::Participant& participant, const std::string& topic,
                       const std::string& reader_profile, std::uint32_t satellite_id)
    : satellite_id_(satellite_id),
      faults_(topic),
      reader_(participant, topic, reader_profile,
              [this](const adcs::msg::WheelTelemetry& s, const dds::fdds::SampleInfo& info,
                     std::int64_t rx_ns) {
                if (!dds::Admit(s, info, satellite_id_, gate_, faults_)) return;
                MeasuredWheels m;
                m.rx_mono_ns = rx_ns;
                m.usable = true;
                m.answers_seq = s.answers().seq();
                for (std::size_t k = 0; k < 3; ++k) {
                  const adcs::msg::WheelState& w = s.wheels()[k];
                  m.applied_torque_nm[k] = w.applied_torque_nm();
                  m.momentum_nms[k] = w.momentum_nms();
                  if ((w.faults() & adcs::msg::WHEEL_FAULT_TIMEOUT) != 0U) m.usable = false;
                }
                {
                  const std::lock_guard<std::mutex> lock(mutex_);
                  slot_.Store(m);
                }
                arrived_.notify_one();
              }) {}

std::optional<MeasuredWheels> WheelInput::WaitForAnswer(std::uint64_t seq,
                                                        std::chrono::milliseconds timeout,
                                                        const std::atomic<bool>& stop) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    if (const auto m = slot_.Load(); m && m->usable && m->answers_seq == seq) return m;
    if (stop.load() || std::chrono::steady_clock::now() >= end) return std::nullopt;
    // Short waits so a stop request is seen promptly.
    arrived_.wait_for(lock, std::chrono::milliseconds(20));
  }
}

}  // namespace adcs::plant_node
