#include "adcs/wheel/core/command_encoder.h"

#include <algorithm>

#include "adcs/common/wheel_model.h"
#include "adcs/wheel/protocol/codec.h"

namespace adcs::wheel {

CommandEncoder::CommandEncoder(const WheelProfile& profile, double command_period_s) noexcept
    : profile_(profile),
      command_period_s_(command_period_s),
      plausibility_(SpeedPlausibility::FromProfile(profile)) {}

bool CommandEncoder::TrackSpeed(std::size_t k, const WheelReading& measured,
                                std::int64_t now_ns) noexcept {
  const bool plausible =
      speed_known_[k]
          ? plausibility_.Plausible(measured.speed_radps, known_speed_radps_[k], now_ns - known_ns_[k])
          : plausibility_.Plausible(measured.speed_radps);
  if (plausible) {
    known_speed_radps_[k] = measured.speed_radps;
    known_ns_[k] = now_ns;
    speed_known_[k] = true;
  }
  return plausible;
}

std::array<can_frame, kWheelCount> CommandEncoder::Encode(
    const std::array<double, kWheelCount>& torque_cmd_nm, bool failsafe,
    const WheelTelemetrySet& telemetry, std::int64_t now_ns) noexcept {
  std::array<can_frame, kWheelCount> frames{};
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto wheel = static_cast<std::uint8_t>(k);
    const double torque_nm =
        failsafe ? 0.0 : adcs::LimitWheelTorque(torque_cmd_nm[k], profile_.torque_limit_nm);
    limited_[k] = !failsafe && torque_nm != torque_cmd_nm[k];
    const std::uint8_t counter = counters_[k]++;
    if (profile_.mode == WheelMode::kTorque) {
      frames[k] = EncodeTorqueCommand(TorqueCommand{wheel, torque_nm, failsafe}, counter);
      continue;
    }
    const WheelReading& measured = telemetry.wheels[k];
    const bool plausible = measured.fresh && TrackSpeed(k, measured, now_ns);
    if (failsafe) {
      seeded_[k] = false;  // re-seed from the measured speed when commands return
    } else {
      // Seeds come only from a present wheel; one seeded before keeps its reference through a
      // telemetry timeout (commands still reach it, as torque frames do in torque mode).
      if (!seeded_[k] && measured.fresh) {
        if (plausible) {
          speed_ref_radps_[k] = measured.speed_radps;
          seeded_[k] = true;
        } else {
          ++seeds_rejected_[k];  // never used: the wheel stays held
        }
      }
      if (seeded_[k]) {
        // Δω = T·dt / I_w: the speed a momentum step T·dt gives (one formula, wheel_model.h).
        speed_ref_radps_[k] += adcs::WheelSpeed(torque_nm * command_period_s_,
                                                 profile_.rotor_inertia_kgm2);
        speed_ref_radps_[k] =
            std::clamp(speed_ref_radps_[k], -profile_.max_speed_radps, profile_.max_speed_radps);
      }
    }
    // Without a trusted measured speed to start from, a speed wheel is held (fail safe).
    const bool hold = failsafe || !seeded_[k];
    frames[k] = EncodeSpeedCommand(SpeedCommand{wheel, speed_ref_radps_[k], hold}, counter);
  }
  return frames;
}

}  // namespace adcs::wheel
