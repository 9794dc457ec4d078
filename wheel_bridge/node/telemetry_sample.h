#pragma once
/// @file
/// The WheelTelemetry topic sample the bridge publishes, filled from the bridge core (pure, no
/// allocation). Per wheel:
///   speed_radps, momentum_nms (I_w ω), applied_torque_nm: from WheelMotion;
///   temperature_c: from WheelHealth (NaN until one arrived);
///   status: ENABLED (wheel's bit), SATURATED (bridge limited the command or the wheel says so),
///           SAFE (bridge watchdog in fail-safe, or the wheel's own watchdog tripped);
///   faults: TIMEOUT (no WheelMotion within the telemetry timeout, or the bus is off/down),
///           OVERTEMP (wheel's bit), OVERSPEED (|ω| > profile max), BAD_FRAME (frames of any
///           wheel were rejected since the previous sample);
///   commands_rx: commands the bridge accepted; telemetry_tx: frames accepted from the wheel;
///   errors: the wheel's lost frames + its rejected commands + all rejected frames + bus
///           error frames.
///   answers_seq: seq of the command the wheel applies (its echo, BridgeCore::applied), 0 when
///           none or not fresh.
/// Whole sample:
///   answers, command_frame_tx_mono_ns: BridgeCore::answers() (zero when it answers nothing);
///   bus_state: BUS_STATE_* of the bridge's BusState; bus_error_frames, bus_off_episodes,
///           frames_dropped_on_write, frames_rejected: the bridge's totals.
/// sim_time_s is NaN: a wheel on the bus has no plant clock.

#include <cstdint>

#include "adcs/idl/topics.h"
#include "adcs/wheel/core/bridge_core.h"

namespace adcs::wheel {

/// The BUS_STATE_* constant (idl/wheel_telemetry.idl) of a bus state.
std::uint32_t ToBusStateConst(BusState state) noexcept;

/// Fills `sample` (stamp and satellite are set by the caller). `rejected_before` is the
/// rejected-frame total at the previous sample; returns the total now.
std::uint64_t FillTelemetrySample(const BridgeCore& core, std::uint64_t rejected_before,
                                  adcs::msg::WheelTelemetry& sample) noexcept;

}  // namespace adcs::wheel
