#include "adcs/wheel/core/bridge_core.h"

#include <algorithm>
#include <cmath>

#include <time.h>

#include <span>

#include "adcs/wheel/protocol/codec.h"
#include "adcs/wheel/protocol/signal_codec.h"

namespace adcs::wheel {
namespace {

std::int64_t MonotonicNowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// The echo slot of a command frame and whether it carries a command (not fail-safe / held).
struct SentFrame {
  std::size_t slot{0};
  bool carries_command{false};
};

// Reads the frame the encoder just built (its fields, no checks: it is our own valid frame).
SentFrame Inspect(const can_frame& frame) noexcept {
  const std::uint64_t word = PayloadWord(std::span<const std::uint8_t, 8>(frame.data));
  const bool torque = FindMessage(frame.can_id, nullptr) == &kTorqueCommandMsg;
  const bool failsafe = ExtractRaw(word, torque ? sig::kTorqueFailsafe : sig::kSpeedFailsafe) != 0;
  return SentFrame{static_cast<std::size_t>(ExtractRaw(word, sig::kCounter)) % kEchoWindow, !failsafe};
}

}  // namespace

BridgeCore::BridgeCore(const BridgeCoreConfig& config, const WheelProfile& profile,
                       std::int64_t start_ns)
    : config_(config),
      profile_(profile),
      start_ns_(start_ns),
      next_heartbeat_ns_(start_ns),
      watchdog_(config.watchdog_deadline_ns),
      encoder_(profile, static_cast<double>(config.command_period_ns) * 1e-9),
      receiver_(profile.rotor_inertia_kgm2, config.telemetry_timeout_ns,
                SpeedPlausibility::FromProfile(profile)) {}

CommandVerdict BridgeCore::OnCommand(const ReceivedTorqueCommand& command, std::int64_t now_ns) noexcept {
  if (!std::all_of(command.wheel_torque_cmd_nm.begin(), command.wheel_torque_cmd_nm.end(),
                   [](double t) { return std::isfinite(t); })) {
    ++counters_.commands_not_finite;
    return CommandVerdict::kNotFinite;
  }
  if (have_command_ && command.order <= last_command_.order) {
    ++counters_.commands_not_newer;
    return CommandVerdict::kNotNewer;
  }
  last_command_ = command;
  have_command_ = true;
  command_first_tx_ns_ = 0;
  watchdog_.Feed(now_ns);
  ++counters_.commands_accepted;
  return CommandVerdict::kAccepted;
}

void BridgeCore::AppendWheelFrames(std::int64_t now_ns, CycleFrames& out) noexcept {
  failsafe_ = watchdog_.Expired(now_ns);
  const auto wheels =
      encoder_.Encode(last_command_.wheel_torque_cmd_nm, failsafe_, receiver_.telemetry(), now_ns);
  const Stamp stamp = last_command_.stamp;
  for (std::size_t k = 0; k < wheels.size(); ++k) {
    const SentFrame sent = Inspect(wheels[k]);
    cycle_slot_[k] = sent.slot;
    cycle_carries_[k] = sent.carries_command;
    sent_[k][sent.slot] =
        sent.carries_command ? FrameOrigin{stamp, command_first_tx_ns_} : FrameOrigin{};
    out.frames[static_cast<std::size_t>(out.count++)] = wheels[k];
    cycle_frames_[k] = wheels[k];
  }
  out.wheel_frames = static_cast<int>(wheels.size());
  wheel_frames_due_ = false;
}

CycleFrames BridgeCore::Cycle(std::int64_t now_ns) noexcept {
  ++counters_.cycles;
  receiver_.CheckTimeouts(now_ns);
  CycleFrames out{};
  if (wheel_frames_due_) {
    AppendWheelFrames(now_ns, out);
  } else {
    failsafe_ = watchdog_.Expired(now_ns);  // frames went out early in this period
  }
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
  wheel_frames_due_ = true;  // the next period's frames
  return out;
}

CycleFrames BridgeCore::CommandFrames(std::int64_t now_ns) noexcept {
  CycleFrames out{};
  if (wheel_frames_due_ && have_command_) {
    ++counters_.early_sends;
    AppendWheelFrames(now_ns, out);
  }
  return out;
}

void BridgeCore::OnReceive(ReceiveStatus status, const ReceivedFrame& rx, std::int64_t now_ns) noexcept {
  bus_.OnReceive(status);
  if (status == ReceiveStatus::kErrorFrame) {
    bus_.OnErrorFrame(rx.frame);
  } else if (status == ReceiveStatus::kFrame) {
    bus_.OnValidFrame();
    if (receiver_.OnFrame(rx, now_ns) != FrameStatus::kOk) return;
    if (!receiver_.last_frame_used()) return;  // held back: the wheel is not present yet
    std::uint8_t k = 0;
    if (FindMessage(rx.frame.can_id, &k) != &kWheelMotionMsg) return;
    const WheelReading& w = receiver_.telemetry().wheels[k];
    applied_[k] = w.cmd_echo_valid ? sent_[k][w.cmd_echo % kEchoWindow] : FrameOrigin{};
  }
}

void BridgeCore::OnSend(SendStatus status) noexcept { bus_.OnSend(status); }

void BridgeCore::OnFramesWritten(std::int64_t tx_mono_ns) noexcept {
  if (!have_command_ || failsafe_ || command_first_tx_ns_ != 0) return;
  command_first_tx_ns_ = tx_mono_ns;
  for (std::size_t k = 0; k < cycle_slot_.size(); ++k) {
    if (cycle_carries_[k]) sent_[k][cycle_slot_[k]].first_tx_mono_ns = tx_mono_ns;
  }
}

FrameOrigin BridgeCore::answers() const noexcept {
  FrameOrigin oldest{};
  bool any = false;
  for (std::size_t k = 0; k < applied_.size(); ++k) {
    if (!receiver_.telemetry().wheels[k].fresh) continue;
    const FrameOrigin& a = applied_[k];
    if (a.first_tx_mono_ns == 0) return FrameOrigin{};  // this wheel applies no command
    if (!any || a.command.mono_ns < oldest.command.mono_ns) oldest = a;
    any = true;
  }
  return oldest;
}

bool BridgeCore::RunCycle(CanSocket& socket, std::int64_t now_ns) noexcept {
  ReceivedFrame rx{};
  int n = 0;
  for (; n < config_.max_rx_frames_per_cycle; ++n) {
    const ReceiveStatus s = socket.Receive(rx);
    if (s == ReceiveStatus::kEmpty) break;
    OnReceive(s, rx, now_ns);
  }
  if (n == config_.max_rx_frames_per_cycle) ++counters_.rx_drain_limited;
  return Send(socket, Cycle(now_ns)) > 0;
}

bool BridgeCore::RunCommand(CanSocket& socket, std::int64_t now_ns) noexcept {
  return Send(socket, CommandFrames(now_ns)) > 0;
}

CycleFrames BridgeCore::UnansweredFrames(std::uint64_t seq) const noexcept {
  CycleFrames out{};
  for (std::size_t k = 0; k < kWheelCount; ++k) {
    if (applied_[k].first_tx_mono_ns != 0 && applied_[k].command.seq == seq) continue;
    out.frames[static_cast<std::size_t>(out.count++)] = cycle_frames_[k];
  }
  out.wheel_frames = out.count;
  return out;
}

int BridgeCore::ResendUnanswered(CanSocket& socket, std::uint64_t seq) noexcept {
  return Send(socket, UnansweredFrames(seq));
}

int BridgeCore::Send(CanSocket& socket, const CycleFrames& frames) noexcept {
  int wheel_frames_written = 0;
  for (int i = 0; i < frames.count; ++i) {
    const SendStatus s = socket.Send(frames.frames[static_cast<std::size_t>(i)]);
    OnSend(s);
    if (i < frames.wheel_frames && s == SendStatus::kSent) ++wheel_frames_written;
  }
  if (wheel_frames_written > 0) OnFramesWritten(MonotonicNowNs());
  return wheel_frames_written;
}

BridgeStatus BridgeCore::status() const noexcept {
  BridgeStatus s = counters_;
  s.failsafe = failsafe_;
  s.watchdog_trips = watchdog_.trips();
  s.watchdog_recoveries = watchdog_.recoveries();
  s.bus_state = bus_.state();
  s.bus = bus_.counters();
  for (std::size_t k = 0; k < kWheelCount; ++k) {
    const PresenceCounters& p = receiver_.presence(k);
    s.wheel_presences += p.presences;
    s.frames_held += p.held_frames;
    s.presence_run_restarts += p.run_restarts;
    s.implausible_speeds += p.implausible_speed;
    s.seeds_rejected += encoder_.seeds_rejected()[k];
  }
  return s;
}

}  // namespace adcs::wheel
