#include "adcs/wheel/core/bridge_core.h"

#include <algorithm>
#include <cmath>

#include "adcs/wheel/protocol/codec.h"

namespace adcs::wheel {

BridgeCore::BridgeCore(const BridgeCoreConfig& config, const WheelProfile& profile,
                       std::int64_t start_ns)
    : config_(config),
      profile_(profile),
      start_ns_(start_ns),
      next_heartbeat_ns_(start_ns),
      watchdog_(config.watchdog_deadline_ns),
      encoder_(profile, static_cast<double>(config.command_period_ns) * 1e-9),
      receiver_(profile.rotor_inertia_kgm2, config.telemetry_timeout_ns) {}

CommandVerdict BridgeCore::OnCommand(const TorqueCommandSet& command, std::int64_t now_ns) noexcept {
  if (!std::all_of(command.torque_cmd_nm.begin(), command.torque_cmd_nm.end(),
                   [](double t) { return std::isfinite(t); })) {
    ++counters_.commands_not_finite;
    return CommandVerdict::kNotFinite;
  }
  if (have_command_ && command.seq <= last_command_.seq) {
    ++counters_.commands_not_newer;
    return CommandVerdict::kNotNewer;
  }
  last_command_ = command;
  have_command_ = true;
  watchdog_.Feed(now_ns);
  ++counters_.commands_accepted;
  return CommandVerdict::kAccepted;
}

CycleFrames BridgeCore::Cycle(std::int64_t now_ns) noexcept {
  ++counters_.cycles;
  receiver_.CheckTimeouts(now_ns);
  failsafe_ = watchdog_.Expired(now_ns);
  CycleFrames out{};
  const auto wheels = encoder_.Encode(last_command_.torque_cmd_nm, failsafe_, receiver_.telemetry());
  for (const can_frame& f : wheels) out.frames[static_cast<std::size_t>(out.count++)] = f;
  if (now_ns >= next_heartbeat_ns_) {
    BridgeHeartbeat hb{};
    hb.state = failsafe_ ? BridgeState::kFailsafe : BridgeState::kRunning;
    hb.watchdog_trips = static_cast<std::uint8_t>(std::min<std::uint64_t>(watchdog_.trips(), 255));
    hb.uptime_ms = static_cast<std::uint32_t>((now_ns - start_ns_) / 1'000'000);
    out.frames[static_cast<std::size_t>(out.count++)] = EncodeBridgeHeartbeat(hb, heartbeat_counter_++);
    // Next heartbeat one period later; skip missed periods rather than burst.
    next_heartbeat_ns_ += config_.heartbeat_period_ns *
                          (1 + (now_ns - next_heartbeat_ns_) / config_.heartbeat_period_ns);
  }
  return out;
}

void BridgeCore::OnReceive(ReceiveStatus status, const ReceivedFrame& rx, std::int64_t now_ns) noexcept {
  bus_.OnReceive(status);
  if (status == ReceiveStatus::kErrorFrame) {
    bus_.OnErrorFrame(rx.frame);
  } else if (status == ReceiveStatus::kFrame) {
    bus_.OnValidFrame();
    receiver_.OnFrame(rx, now_ns);
  }
}

void BridgeCore::OnSend(SendStatus status) noexcept { bus_.OnSend(status); }

void BridgeCore::RunCycle(CanSocket& socket, std::int64_t now_ns) noexcept {
  ReceivedFrame rx{};
  int n = 0;
  for (; n < config_.max_rx_frames_per_cycle; ++n) {
    const ReceiveStatus s = socket.Receive(rx);
    if (s == ReceiveStatus::kEmpty) break;
    OnReceive(s, rx, now_ns);
  }
  if (n == config_.max_rx_frames_per_cycle) ++counters_.rx_drain_limited;
  const CycleFrames frames = Cycle(now_ns);
  for (int i = 0; i < frames.count; ++i) {
    OnSend(socket.Send(frames.frames[static_cast<std::size_t>(i)]));
  }
}

BridgeStatus BridgeCore::status() const noexcept {
  BridgeStatus s = counters_;
  s.failsafe = failsafe_;
  s.watchdog_trips = watchdog_.trips();
  s.watchdog_recoveries = watchdog_.recoveries();
  s.bus_state = bus_.state();
  s.bus = bus_.counters();
  return s;
}

}  // namespace adcs::wheel
