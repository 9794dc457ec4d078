#pragma once
/// @file
/// Turns received telemetry frames into a WheelTelemetrySet: decode (id, length, CRC, range),
/// then the per-id rolling-counter check; every rejected frame is counted by reason and never
/// reaches the telemetry. Pure apart from the caller-supplied time; no allocation, no locks,
/// no logging, no throwing.
///
/// Presence. A wheel counts as present (WheelReading::fresh) only after a run of kPresenceRun
/// motion frames with consecutive counters (+1 each), each passing the frame checks and each
/// with a plausible speed (SpeedPlausibility, against the last speed the telemetry held). This
/// holds at first contact and again after every telemetry timeout. Until then the wheel's
/// frames (motion and health) are held back: they never reach the telemetry, and they are
/// counted in PresenceCounters. A held frame out of sequence restarts the run from itself; a
/// frame with an implausible speed cannot be the wheel's and is dropped, leaving the run as
/// is. A present wheel whose motion frames stop for longer than the timeout is marked not
/// present and its counter trackers are reset, so a restarted wheel is accepted again after a
/// new run. Once present, frames pass on the counter check alone (as before).
///
/// Why kPresenceRun = 6. Noise passes the CRC-8 with probability 1/256 per frame; a
/// CRC-passing noise frame then carries counter (previous + 1) with probability 1/256. A run
/// starts at any passing frame and needs 5 more passing frames, each exactly +1 on the one
/// before (any passing frame out of sequence restarts it), so per passing noise frame
/// P(run of 6) = 256^-5 ≈ 9.1e-13, less still with the range and speed checks. The issue's
/// probe (20 000 frames, 72 past the CRC) would form one with probability ≈ 6.5e-11; a babbler
/// filling a 1 Mbit/s bus on one id (≈ 9 000 frames/s, ≈ 35 past the CRC per second) about
/// once in 1 000 years. A real wheel at 1 kHz is present 5 ms after its first frame.

#include <array>
#include <cstdint>

#include "adcs/wheel/can/can_io.h"
#include "adcs/wheel/core/wheel_telemetry.h"
#include "adcs/wheel/profile/wheel_profile.h"
#include "adcs/wheel/protocol/counter_tracker.h"

namespace adcs::wheel {

/// Whether a measured wheel speed can be true: |ω| within the wheel's maximum, and, when a
/// last known speed ω_last exists from Δt ago, |ω − ω_last| ≤ kAccelMargin · a_max · Δt +
/// kSlack_radps, with a_max = torque_limit / I_w (the motor cannot spin the rotor faster).
struct SpeedPlausibility {
  /// Margin on a_max: a wheel may exceed the bridge's torque limit a little.
  static constexpr double kAccelMargin = 2.0;
  /// Allowance for quantisation (0.25 rad/s on the wire) and the stamps' cycle granularity.
  static constexpr double kSlack_radps = 1.0;

  double max_speed_radps{2.0e6};   ///< |ω| bound [rad/s] (profile; the wire's by default).
  double max_accel_radps2{3.0 / 0.7259e-4};  ///< a_max [rad/s²] (wire torque 3 N m / I_w).

  /// The profile's bounds: max_speed_radps and torque_limit_nm / rotor_inertia_kgm2.
  static SpeedPlausibility FromProfile(const WheelProfile& profile) noexcept;
  /// Within the speed bound only (no last known speed).
  bool Plausible(double speed_radps) const noexcept;
  /// Within the speed bound and reachable from last_radps in dt_ns [ns] (dt < 0 counts as 0).
  bool Plausible(double speed_radps, double last_radps, std::int64_t dt_ns) const noexcept;
};

/// What the presence rule did with one wheel's frames.
struct PresenceCounters {
  std::uint64_t presences{0};         ///< Times the wheel became present (first and after timeouts).
  std::uint64_t held_frames{0};       ///< Frames past the frame checks, held back: not present
                                      ///< yet (implausible ones are counted below instead).
  std::uint64_t run_restarts{0};      ///< Held motion frames out of sequence: the run restarted.
  std::uint64_t implausible_speed{0}; ///< Held motion frames with an implausible speed, dropped.
};

class TelemetryReceiver {
 public:
  /// Motion frames with consecutive counters that make a wheel present.
  static constexpr int kPresenceRun = 6;

  /// @param rotor_inertia_kgm2  I_w [kg m²] > 0 (momentum = I_w · speed).
  /// @param timeout_ns          silence after which a wheel is not present [ns] > 0.
  /// Speeds are checked against the wire's bounds (SpeedPlausibility{}).
  TelemetryReceiver(double rotor_inertia_kgm2, std::int64_t timeout_ns) noexcept;
  /// As above, with the speed bounds of a wheel profile (SpeedPlausibility::FromProfile).
  TelemetryReceiver(double rotor_inertia_kgm2, std::int64_t timeout_ns,
                    const SpeedPlausibility& plausibility) noexcept;

  /// One received data frame at now_ns (CLOCK_MONOTONIC). kOk when it passed every frame
  /// check (id, length, CRC, range, counter); it reached the telemetry when last_frame_used()
  /// (false: held back, the wheel is not present yet, or its speed was implausible).
  FrameStatus OnFrame(const ReceivedFrame& rx, std::int64_t now_ns) noexcept;
  /// Marks wheels silent for longer than the timeout as not present (re-armed: a new run).
  void CheckTimeouts(std::int64_t now_ns) noexcept;

  /// True when the last OnFrame updated the telemetry.
  bool last_frame_used() const noexcept { return last_frame_used_; }
  const WheelTelemetrySet& telemetry() const noexcept { return telemetry_; }
  /// Presence counters of wheel k (0..2).
  const PresenceCounters& presence(std::size_t k) const noexcept { return presence_[k]; }
  const SpeedPlausibility& plausibility() const noexcept { return plausibility_; }

 private:
  FrameStatus Reject(FrameStatus status) noexcept;
  /// A motion frame of a wheel that is not present: the run rule. True when it completed it.
  bool AdvanceRun(std::size_t k, const WheelMotion& m, std::uint8_t counter, std::int64_t now_ns) noexcept;

  double rotor_inertia_kgm2_;
  std::int64_t timeout_ns_;
  SpeedPlausibility plausibility_;
  std::array<CounterTracker, kWheelCount> motion_counters_{};
  std::array<CounterTracker, kWheelCount> health_counters_{};
  std::array<std::int64_t, kWheelCount> last_motion_ns_{};
  std::array<int, kWheelCount> run_length_{};          ///< In-sequence held frames so far.
  std::array<std::uint8_t, kWheelCount> run_counter_{};  ///< Counter of the run's last frame.
  std::array<bool, kWheelCount> speed_known_{};        ///< The telemetry held a speed before.
  std::array<PresenceCounters, kWheelCount> presence_{};
  bool last_frame_used_{false};
  WheelTelemetrySet telemetry_{};
};

}  // namespace adcs::wheel
