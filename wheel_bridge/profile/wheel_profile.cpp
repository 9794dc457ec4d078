#include "adcs/wheel/profile/wheel_profile.h"

#include "adcs/config/yaml_reader.h"
#include "adcs/wheel/protocol/signal_table.h"

namespace adcs::wheel {

WheelProfile LoadWheelProfile(const std::string& path) {
  const auto root = config::YamlReader::Load(path);
  root.RejectUnknownKeys({"wheel_profile"});
  const auto p = root.Child("wheel_profile");
  p.RejectUnknownKeys({"name", "mode", "torque_limit_nm", "rotor_inertia_kgm2", "time_constant_s",
                       "speed_loop_time_constant_s", "max_speed_radps"});
  WheelProfile out{};
  out.name = p.String("name");
  out.mode = p.Choice("mode", {"torque", "speed"}) == "speed" ? WheelMode::kSpeed
                                                             : WheelMode::kTorque;
  // The limit must be representable on the wire (TorqueCmd range).
  out.torque_limit_nm = p.NumberIn("torque_limit_nm", 0.0, sig::kTorqueCmd.max);
  if (!(out.torque_limit_nm > 0.0)) p.Fail("torque_limit_nm", "expected a positive number, got '0'");
  out.rotor_inertia_kgm2 = p.PositiveNumber("rotor_inertia_kgm2");
  out.time_constant_s = p.PositiveNumber("time_constant_s");
  out.speed_loop_time_constant_s =
      p.PositiveNumber("speed_loop_time_constant_s", out.speed_loop_time_constant_s);
  if (p.Has("max_speed_radps")) {
    out.max_speed_radps = p.NumberIn("max_speed_radps", 0.0, sig::kSpeedRef.max);
    if (!(out.max_speed_radps > 0.0)) p.Fail("max_speed_radps", "expected a positive number, got '0'");
  }
  return out;
}

const char* ToString(WheelMode mode) { return mode == WheelMode::kSpeed ? "speed" : "torque"; }

}  // namespace adcs::wheel
