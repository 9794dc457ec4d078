#include "adcs/wheel/emulator/wheel_emulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <variant>

#include "adcs/wheel/protocol/codec.h"

namespace adcs::wheel {
namespace {

std::uint64_t CyclesPer(double period_s, double step_s) {
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(period_s / step_s)));
}

bool EveryN(const FaultConfig& f, std::uint64_t index) {
  return index % static_cast<std::uint64_t>(f.every_n) == 0;
}

}  // namespace

WheelEmulator::WheelEmulator(const EmulatorConfig& config)
    : config_(config),
      wheels_{SimulatedWheel(config.profile), SimulatedWheel(config.profile),
              SimulatedWheel(config.profile)},
      motion_every_(CyclesPer(config.motion_period_s, config.step_s)),
      health_every_(CyclesPer(config.health_period_s, config.step_s)) {}

void WheelEmulator::RejectCommand(int wheel, FrameStatus status) noexcept {
  ++counters_.rejected[static_cast<std::size_t>(status)];
  if (wheel < 0) return;
  WheelState& s = state_[static_cast<std::size_t>(wheel)];
  s.cmd_rejected = true;
  if (s.rx_errors < 255) ++s.rx_errors;
}

int WheelEmulator::OnCommandFrame(const can_frame& frame, double t_s) noexcept {
  ++counters_.frames_handled;
  const Decoded<Command> d = DecodeCommand(frame);
  std::uint8_t instance = 0;
  const MessageSpec* msg = FindMessage(frame.can_id & CAN_SFF_MASK, &instance);
  const int wheel = (msg != nullptr && msg->instances == kWheelCount) ? instance : -1;
  if (!d.ok()) {
    RejectCommand(d.status == FrameStatus::kUnknownId ? -1 : wheel, d.status);
    return -1;
  }
  if (std::holds_alternative<BridgeHeartbeat>(d.value)) {
    if (heartbeat_counter_.Check(d.counter) == FrameStatus::kOk) {
      ++counters_.heartbeats;
    } else {
      ++counters_.heartbeats_rejected;
    }
    return -1;
  }
  const bool is_speed = std::holds_alternative<SpeedCommand>(d.value);
  if (is_speed != (config_.profile.mode == WheelMode::kSpeed)) {
    ++counters_.wrong_mode;
    RejectCommand(wheel, FrameStatus::kUnknownId);
    return -1;
  }
  WheelState& s = state_[static_cast<std::size_t>(wheel)];
  const FrameStatus c = (is_speed ? s.speed_counter : s.torque_counter).Check(d.counter);
  if (c != FrameStatus::kOk) {
    RejectCommand(wheel, c);
    return -1;
  }
  SimulatedWheel& w = wheels_[static_cast<std::size_t>(wheel)];
  bool failsafe = false;
  if (is_speed) {
    const auto& sc = std::get<SpeedCommand>(d.value);
    failsafe = sc.failsafe;
    if (!failsafe) w.CommandSpeed(std::clamp(sc.speed_ref_radps, -config_.profile.max_speed_radps,
                                             config_.profile.max_speed_radps));
  } else {
    const auto& tc = std::get<TorqueCommand>(d.value);
    failsafe = tc.failsafe;
    if (!failsafe) w.CommandTorque(tc.torque_cmd_nm);
  }
  if (failsafe) w.Hold();
  s.cmd_rejected = false;
  s.last_cmd_counter = d.counter;
  s.last_command_s = t_s;
  ++counters_.commands_accepted;
  return wheel;
}

void WheelEmulator::ReceiveCommands(CanSocket& socket, double t_s) noexcept {
  ReceivedFrame rx{};
  for (int i = 0; i < 64; ++i) {
    const ReceiveStatus r = socket.Receive(rx);
    if (r == ReceiveStatus::kEmpty) break;
    if (r == ReceiveStatus::kFrame) OnCommandFrame(rx.frame, t_s);
  }
}

void WheelEmulator::Send(CanSocket& socket, const can_frame& frame) noexcept {
  if (socket.Send(frame) == SendStatus::kSent) {
    ++counters_.telemetry_sent;
  } else {
    ++counters_.telemetry_send_failed;
  }
}

void WheelEmulator::SendDelayed(CanSocket& socket, double t_s) noexcept {
  for (Delayed& d : delayed_) {
    if (d.used && t_s >= d.send_at_s) {
      Send(socket, d.frame);
      d.used = false;
    }
  }
}

void WheelEmulator::SendTelemetry(CanSocket& socket, int wheel, can_frame frame, double t_s) noexcept {
  WheelState& s = state_[static_cast<std::size_t>(wheel)];
  const std::uint64_t index = s.frame_index++;
  auto active = [&](FaultKind k) {
    const FaultConfig& f = config_.fault(k);
    const bool hit = f.ActiveFor(wheel, t_s) && (k == FaultKind::kSilence || EveryN(f, index));
    if (hit) ++counters_.faults_injected[static_cast<std::size_t>(k)];
    return hit;
  };
  if (active(FaultKind::kSilence) || active(FaultKind::kDrop)) return;
  if (active(FaultKind::kBadCrc)) frame.data[7] = static_cast<std::uint8_t>(~frame.data[7]);
  if (active(FaultKind::kDelay)) {
    const auto slot = std::find_if(delayed_.begin(), delayed_.end(), [](const Delayed& d) { return !d.used; });
    if (slot != delayed_.end()) *slot = Delayed{frame, t_s + config_.fault(FaultKind::kDelay).delay_s, true};
    return;
  }
  Send(socket, frame);
  if (active(FaultKind::kRepeat)) Send(socket, frame);
}

void WheelEmulator::SendWheelFrames(CanSocket& socket, int k, bool stuck, bool health,
                                    double t_s) noexcept {
  WheelState& s = state_[static_cast<std::size_t>(k)];
  const SimulatedWheel& w = wheels_[static_cast<std::size_t>(k)];
  const auto wheel = static_cast<std::uint8_t>(k);
  SendTelemetry(socket, k,
                EncodeWheelMotion(WheelMotion{wheel, w.speed_radps(), w.torque_nm(),
                                              s.last_cmd_counter, !s.watchdog_tripped},
                                  s.motion_counter++),
                t_s);
  if (!health) return;
  WheelHealth h{};
  h.wheel = wheel;
  h.current_a = w.torque_nm() / config_.torque_constant_nm_per_a;
  h.temperature_degc = config_.temperature_degc;
  h.status.enabled = true;
  h.status.torque_limited = w.limited();
  h.status.watchdog_tripped = s.watchdog_tripped;
  h.status.stuck = stuck;
  h.status.speed_mode = config_.profile.mode == WheelMode::kSpeed;
  h.status.cmd_rejected = s.cmd_rejected;
  h.status.fault = stuck;
  h.last_cmd_counter = s.last_cmd_counter;
  h.rx_error_count = s.rx_errors;
  SendTelemetry(socket, k, EncodeWheelHealth(h, s.health_counter++), t_s);
}

void WheelEmulator::Cycle(CanSocket& socket) noexcept {
  const double t_s = time_s();
  const std::uint64_t n = counters_.cycles++;
  ReceiveCommands(socket, t_s);
  for (int k = 0; k < kWheelCount; ++k) {
    WheelState& s = state_[static_cast<std::size_t>(k)];
    SimulatedWheel& w = wheels_[static_cast<std::size_t>(k)];
    const bool expired = s.last_command_s < 0.0 || t_s - s.last_command_s > config_.command_timeout_s;
    if (expired && !s.watchdog_tripped) ++counters_.watchdog_trips;
    s.watchdog_tripped = expired;
    if (expired) w.Hold();
    const bool stuck = config_.fault(FaultKind::kStuck).ActiveFor(k, t_s);
    if (stuck) ++counters_.faults_injected[static_cast<std::size_t>(FaultKind::kStuck)];
    w.Step(config_.step_s, stuck);
    if (n % motion_every_ == 0) SendWheelFrames(socket, k, stuck, n % health_every_ == 0, t_s);
  }
  SendDelayed(socket, t_s);
}

void WheelEmulator::StepWheel(CanSocket& socket, int k, std::uint64_t steps_per_command) noexcept {
  WheelState& s = state_[static_cast<std::size_t>(k)];
  SimulatedWheel& w = wheels_[static_cast<std::size_t>(k)];
  s.watchdog_tripped = false;  // commanded just now, in this wheel's own time
  bool stuck = false;
  bool health = false;
  for (std::uint64_t i = 0; i < steps_per_command; ++i) {
    const double t_s = static_cast<double>(s.steps) * config_.step_s;
    stuck = config_.fault(FaultKind::kStuck).ActiveFor(k, t_s);
    if (stuck) ++counters_.faults_injected[static_cast<std::size_t>(FaultKind::kStuck)];
    w.Step(config_.step_s, stuck);
    health = health || s.steps % health_every_ == 0;
    ++s.steps;
  }
  ++counters_.lockstep_steps;
  const double t_s = static_cast<double>(s.steps) * config_.step_s;
  SendWheelFrames(socket, k, stuck, health, t_s);
  SendDelayed(socket, t_s);
}

void WheelEmulator::LockstepCycle(CanSocket& socket, std::int64_t idle_ns,
                                  std::uint64_t steps_per_command) noexcept {
  ++counters_.cycles;
  ReceivedFrame rx{};
  ReceiveStatus r = socket.ReceiveFor(rx, std::chrono::nanoseconds(idle_ns));
  if (r == ReceiveStatus::kEmpty) {
    ++counters_.lockstep_idle;
    for (int k = 0; k < kWheelCount; ++k) {
      const WheelState& s = state_[static_cast<std::size_t>(k)];
      const double t_s = static_cast<double>(s.steps) * config_.step_s;
      SendWheelFrames(socket, k, config_.fault(FaultKind::kStuck).ActiveFor(k, t_s), true, t_s);
    }
    return;
  }
  // Every frame queued, up to 64 a cycle, each accepted command stepping its wheel in arrival
  // order. A frame read is always handled: the bridge answers each step's telemetry with the
  // next step's frames at once, so the queue may not empty for many steps.
  for (int i = 1;; ++i) {
    if (r == ReceiveStatus::kFrame) {
      // The time only feeds the realtime watchdog, which lockstep does not use.
      const int k = OnCommandFrame(rx.frame, 0.0);
      if (k >= 0) StepWheel(socket, k, steps_per_command);
    }
    if (i == 64) return;
    r = socket.Receive(rx);
    if (r == ReceiveStatus::kEmpty) return;
  }
}

}  // namespace adcs::wheel
