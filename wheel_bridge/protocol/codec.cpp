#include "adcs/wheel/protocol/codec.h"

#include <array>
#include <cstring>
#include <span>

#include "adcs/common/demand.h"
#include "adcs/wheel/protocol/crc8.h"
#include "adcs/wheel/protocol/signal_codec.h"
#include "adcs/wheel/protocol/signal_table.h"

namespace adcs::wheel {
namespace {

// Builds one frame: id of instance `wheel`, the signals already in `word`, counter and CRC.
can_frame Finish(const MessageSpec& msg, std::uint8_t wheel, std::uint64_t word,
                 std::uint8_t counter) {
  ADCS_DEMAND(wheel < msg.instances);
  can_frame frame{};
  frame.can_id = msg.base_id + wheel;
  frame.len = msg.dlc;
  word = InsertRaw(word, sig::kCounter, counter);
  StoreWord(word, std::span<std::uint8_t, 8>(frame.data));
  frame.data[7] = FrameCrc(frame.can_id, frame.data);
  return frame;
}

std::uint64_t Put(std::uint64_t word, const SignalSpec& spec, double physical) {
  return InsertRaw(word, spec, ToRaw(spec, physical));
}

std::uint64_t PutBit(std::uint64_t word, const SignalSpec& spec, bool bit) {
  return InsertRaw(word, spec, bit ? 1 : 0);
}

double Get(std::uint64_t word, const SignalSpec& spec) {
  return ToPhysical(spec, ExtractRaw(word, spec));
}

bool GetBit(std::uint64_t word, const SignalSpec& spec) { return ExtractRaw(word, spec) != 0; }

// Checks length, CRC and the range of every signal of `msg`; fills counter.
template <class T>
bool CheckFrame(const can_frame& frame, const MessageSpec& msg, Decoded<T>& out,
                std::uint64_t& word) {
  if (frame.len != msg.dlc) {
    out.status = FrameStatus::kWrongLength;
    return false;
  }
  if (frame.data[7] != FrameCrc(frame.can_id, frame.data)) {
    out.status = FrameStatus::kBadCrc;
    return false;
  }
  word = PayloadWord(std::span<const std::uint8_t, 8>(frame.data));
  for (const SignalSpec& spec : msg.signals) {
    if (!InRange(spec, ExtractRaw(word, spec))) {
      out.status = FrameStatus::kOutOfRange;
      return false;
    }
  }
  out.counter = static_cast<std::uint8_t>(ExtractRaw(word, sig::kCounter));
  out.status = FrameStatus::kOk;
  return true;
}

WheelMotion ReadMotion(std::uint64_t word, std::uint8_t wheel) {
  return WheelMotion{wheel, Get(word, sig::kSpeed), Get(word, sig::kTorque),
                     static_cast<std::uint8_t>(ExtractRaw(word, sig::kCmdCounter)),
                     GetBit(word, sig::kCmdValid)};
}

WheelHealth ReadHealth(std::uint64_t word, std::uint8_t wheel) {
  WheelHealth h{};
  h.wheel = wheel;
  h.current_a = Get(word, sig::kCurrent);
  h.temperature_degc = Get(word, sig::kTemperature);
  h.status.enabled = GetBit(word, sig::kEnabled);
  h.status.torque_limited = GetBit(word, sig::kTorqueLimited);
  h.status.watchdog_tripped = GetBit(word, sig::kWatchdogTripped);
  h.status.stuck = GetBit(word, sig::kStuck);
  h.status.over_temperature = GetBit(word, sig::kOverTemperature);
  h.status.speed_mode = GetBit(word, sig::kSpeedMode);
  h.status.cmd_rejected = GetBit(word, sig::kCmdRejected);
  h.status.fault = GetBit(word, sig::kFault);
  h.last_cmd_counter = static_cast<std::uint8_t>(ExtractRaw(word, sig::kLastCmdCounter));
  h.rx_error_count = static_cast<std::uint8_t>(ExtractRaw(word, sig::kRxErrorCount));
  return h;
}

bool IsStandardDataFrame(const can_frame& frame) {
  return (frame.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) == 0;
}

}  // namespace

std::uint8_t FrameCrc(canid_t id, const std::uint8_t (&data)[8]) noexcept {
  const std::array<std::uint8_t, 2> id_bytes{static_cast<std::uint8_t>(id & 0xFFU),
                                             static_cast<std::uint8_t>((id >> 8) & 0x07U)};
  const std::uint8_t state = Crc8J1850Update(0xFF, id_bytes);
  return static_cast<std::uint8_t>(Crc8J1850Update(state, std::span(data, 7)) ^ 0xFFU);
}

const MessageSpec* FindMessage(canid_t id, std::uint8_t* instance) noexcept {
  for (const MessageSpec* msg : kMessages) {
    if (id >= msg->base_id && id < msg->base_id + msg->instances) {
      if (instance != nullptr) *instance = static_cast<std::uint8_t>(id - msg->base_id);
      return msg;
    }
  }
  return nullptr;
}

can_frame EncodeTorqueCommand(const TorqueCommand& cmd, std::uint8_t counter) noexcept {
  std::uint64_t w = Put(0, sig::kTorqueCmd, cmd.torque_cmd_nm);
  w = PutBit(w, sig::kTorqueFailsafe, cmd.failsafe);
  return Finish(kTorqueCommandMsg, cmd.wheel, w, counter);
}

can_frame EncodeSpeedCommand(const SpeedCommand& cmd, std::uint8_t counter) noexcept {
  std::uint64_t w = Put(0, sig::kSpeedRef, cmd.speed_ref_radps);
  w = PutBit(w, sig::kSpeedFailsafe, cmd.failsafe);
  return Finish(kSpeedCommandMsg, cmd.wheel, w, counter);
}

can_frame EncodeBridgeHeartbeat(const BridgeHeartbeat& hb, std::uint8_t counter) noexcept {
  std::uint64_t w = InsertRaw(0, sig::kBridgeState, static_cast<std::int64_t>(hb.state));
  w = InsertRaw(w, sig::kWatchdogTrips, hb.watchdog_trips);
  w = InsertRaw(w, sig::kUptime, hb.uptime_ms);
  return Finish(kBridgeHeartbeatMsg, 0, w, counter);
}

can_frame EncodeWheelMotion(const WheelMotion& m, std::uint8_t counter) noexcept {
  std::uint64_t w = Put(0, sig::kSpeed, m.speed_radps);
  w = Put(w, sig::kTorque, m.torque_nm);
  w = InsertRaw(w, sig::kCmdCounter, m.cmd_counter);  // low 7 bits (InsertRaw masks)
  w = PutBit(w, sig::kCmdValid, m.cmd_valid);
  return Finish(kWheelMotionMsg, m.wheel, w, counter);
}

can_frame EncodeWheelHealth(const WheelHealth& h, std::uint8_t counter) noexcept {
  std::uint64_t w = Put(0, sig::kCurrent, h.current_a);
  w = Put(w, sig::kTemperature, h.temperature_degc);
  w = PutBit(w, sig::kEnabled, h.status.enabled);
  w = PutBit(w, sig::kTorqueLimited, h.status.torque_limited);
  w = PutBit(w, sig::kWatchdogTripped, h.status.watchdog_tripped);
  w = PutBit(w, sig::kStuck, h.status.stuck);
  w = PutBit(w, sig::kOverTemperature, h.status.over_temperature);
  w = PutBit(w, sig::kSpeedMode, h.status.speed_mode);
  w = PutBit(w, sig::kCmdRejected, h.status.cmd_rejected);
  w = PutBit(w, sig::kFault, h.status.fault);
  w = InsertRaw(w, sig::kLastCmdCounter, h.last_cmd_counter);
  w = InsertRaw(w, sig::kRxErrorCount, h.rx_error_count);
  return Finish(kWheelHealthMsg, h.wheel, w, counter);
}

Decoded<Telemetry> DecodeTelemetry(const can_frame& frame) noexcept {
  Decoded<Telemetry> out{};
  out.id = frame.can_id;
  std::uint8_t wheel = 0;
  const MessageSpec* msg = IsStandardDataFrame(frame) ? FindMessage(frame.can_id, &wheel) : nullptr;
  if (msg != &kWheelMotionMsg && msg != &kWheelHealthMsg) {
    out.status = FrameStatus::kUnknownId;
    return out;
  }
  std::uint64_t word = 0;
  if (!CheckFrame(frame, *msg, out, word)) return out;
  if (msg == &kWheelMotionMsg) {
    out.value = ReadMotion(word, wheel);
  } else {
    out.value = ReadHealth(word, wheel);
  }
  return out;
}

Decoded<Command> DecodeCommand(const can_frame& frame) noexcept {
  Decoded<Command> out{};
  out.id = frame.can_id;
  std::uint8_t wheel = 0;
  const MessageSpec* msg = IsStandardDataFrame(frame) ? FindMessage(frame.can_id, &wheel) : nullptr;
  if (msg == nullptr || msg->sender != Sender::kBridge) {
    out.status = FrameStatus::kUnknownId;
    return out;
  }
  std::uint64_t word = 0;
  if (!CheckFrame(frame, *msg, out, word)) return out;
  if (msg == &kTorqueCommandMsg) {
    out.value = TorqueCommand{wheel, Get(word, sig::kTorqueCmd), GetBit(word, sig::kTorqueFailsafe)};
  } else if (msg == &kSpeedCommandMsg) {
    out.value = SpeedCommand{wheel, Get(word, sig::kSpeedRef), GetBit(word, sig::kSpeedFailsafe)};
  } else {
    out.value = BridgeHeartbeat{
        static_cast<BridgeState>(ExtractRaw(word, sig::kBridgeState)),
        static_cast<std::uint8_t>(ExtractRaw(word, sig::kWatchdogTrips)),
        static_cast<std::uint32_t>(ExtractRaw(word, sig::kUptime))};
  }
  return out;
}

}  // namespace adcs::wheel
