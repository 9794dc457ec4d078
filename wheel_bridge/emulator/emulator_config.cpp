#include "adcs/wheel/emulator/emulator_config.h"

#include <filesystem>

#include "adcs/config/yaml_reader.h"

namespace adcs::wheel {
namespace {

FaultConfig LoadFault(const config::YamlReader& f, FaultKind kind) {
  f.RejectUnknownKeys({"wheel", "start_s", "duration_s", "every_n", "delay_s"});
  FaultConfig out{};
  out.enabled = true;
  if (f.Has("wheel")) {
    out.wheel = f.Integer("wheel");
    if (out.wheel < -1 || out.wheel > 2) {
      f.Fail("wheel", "expected -1 (all) or a wheel index 0..2, got '" +
                          std::to_string(out.wheel) + "'");
    }
  }
  out.start_s = f.NonNegativeNumber("start_s", out.start_s);
  if (f.Has("duration_s")) out.duration_s = f.PositiveNumber("duration_s");
  if (f.Has("every_n")) {
    out.every_n = f.Integer("every_n");
    if (out.every_n < 1) {
      f.Fail("every_n", "expected an integer >= 1, got '" + std::to_string(out.every_n) + "'");
    }
  }
  if (kind == FaultKind::kDelay) out.delay_s = f.PositiveNumber("delay_s", out.delay_s);
  return out;
}

}  // namespace

EmulatorConfig LoadEmulatorConfig(const std::string& path) {
  const auto root = config::YamlReader::Load(path);
  root.RejectUnknownKeys({"wheel_emulator", "faults"});
  const auto e = root.Child("wheel_emulator");
  e.RejectUnknownKeys({"interface", "profile", "step_s", "motion_period_s", "health_period_s",
                       "command_timeout_s", "temperature_degc", "torque_constant_nm_per_a"});
  EmulatorConfig out{};
  out.interface = e.String("interface");
  std::filesystem::path profile = e.String("profile");
  if (profile.is_relative()) profile = std::filesystem::path(path).parent_path() / profile;
  out.profile_path = profile.string();
  out.step_s = e.NumberIn("step_s", 1e-5, 0.1);
  out.motion_period_s = e.NumberIn("motion_period_s", out.step_s, 10.0);
  out.health_period_s = e.NumberIn("health_period_s", out.step_s, 10.0);
  out.command_timeout_s = e.PositiveNumber("command_timeout_s");
  if (e.Has("temperature_degc")) out.temperature_degc = e.NumberIn("temperature_degc", -40.0, 125.0);
  out.torque_constant_nm_per_a =
      e.PositiveNumber("torque_constant_nm_per_a", out.torque_constant_nm_per_a);
  if (root.Has("faults")) {
    const auto faults = root.Child("faults");
    faults.RejectUnknownKeys({"stuck", "drop", "delay", "bad_crc", "repeat", "silence"});
    for (int k = 0; k < kFaultKindCount; ++k) {
      if (faults.Has(kFaultNames[static_cast<std::size_t>(k)])) {
        const char* name = kFaultNames[static_cast<std::size_t>(k)];
        out.faults[static_cast<std::size_t>(k)] =
            LoadFault(faults.Child(name), static_cast<FaultKind>(k));
      }
    }
  }
  out.profile = LoadWheelProfile(out.profile_path);
  return out;
}

}  // namespace adcs::wheel
