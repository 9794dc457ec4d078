#include "adcs/wheel/core/command_encoder.h"

#include <algorithm>

#include "adcs/plant/wheel_model.h"
#include "adcs/wheel/protocol/codec.h"

namespace adcs::wheel {

CommandEncoder::CommandEncoder(const WheelProfile& profile, double command_period_s) noexcept
    : profile_(profile), command_period_s_(command_period_s) {}

std::array<can_frame, kWheelCount> CommandEncoder::Encode(
    const std::array<double, kWheelCount>& torque_cmd_nm, bool failsafe,
    const WheelTelemetrySet& telemetry) noexcept {
  std::array<can_frame, kWheelCount> frames{};
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto wheel = static_cast<std::uint8_t>(k);
    const double torque_nm =
        failsafe ? 0.0 : plant::LimitWheelTorque(torque_cmd_nm[k], profile_.torque_limit_nm);
    limited_[k] = !failsafe && torque_nm != torque_cmd_nm[k];
    const std::uint8_t counter = counters_[k]++;
    if (profile_.mode == WheelMode::kTorque) {
      frames[k] = EncodeTorqueCommand(TorqueCommand{wheel, torque_nm, failsafe}, counter);
      continue;
    }
    const WheelReading& measured = telemetry.wheels[k];
    if (failsafe) {
      seeded_[k] = false;  // re-seed from the measured speed when commands return
    } else {
      if (!seeded_[k] && measured.fresh) {
        speed_ref_rad_s_[k] = measured.speed_rad_s;
        seeded_[k] = true;
      }
      if (seeded_[k]) {
        // Δω = T·dt / I_w: the speed a momentum step T·dt gives (one formula, wheel_model.h).
        speed_ref_rad_s_[k] += plant::WheelSpeed(torque_nm * command_period_s_,
                                                 profile_.rotor_inertia_kgm2);
        speed_ref_rad_s_[k] =
            std::clamp(speed_ref_rad_s_[k], -profile_.max_speed_rad_s, profile_.max_speed_rad_s);
      }
    }
    // Without a measured speed to start from, a speed wheel is held (fail safe).
    const bool hold = failsafe || !seeded_[k];
    frames[k] = EncodeSpeedCommand(SpeedCommand{wheel, speed_ref_rad_s_[k], hold}, counter);
  }
  return frames;
}

}  // namespace adcs::wheel
