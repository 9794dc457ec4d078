#include "adcs/wheel/emulator/emulator_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "adcs/config/yaml_reader.h"

namespace adcs::wheel {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string ErrorOf(const std::string& path) {
  try {
    LoadEmulatorConfig(path);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

const std::string kBase =
    "wheel_emulator: {interface: vcan0, profile: " ADCS_DEPLOY_DIR "/wheels/torque_mode.yaml, "
    "step_s: 0.001, motion_period_s: 0.001, health_period_s: 0.1, command_timeout_s: 0.1}\n";

TEST(EmulatorConfigTest, LoadsCommittedFaultExample) {
  // GIVEN deploy/wheels/emulator_faults.yaml WHEN loaded THEN every fault kind is enabled with
  // its values, and the relative profile path resolves next to the file
  const EmulatorConfig c = LoadEmulatorConfig(ADCS_DEPLOY_DIR "/wheels/emulator_faults.yaml");
  EXPECT_EQ(c.profile.name, "paper-torque");
  EXPECT_TRUE(c.fault(FaultKind::kStuck).ActiveFor(1, 1.5));
  EXPECT_FALSE(c.fault(FaultKind::kStuck).ActiveFor(1, 2.5));
  EXPECT_FALSE(c.fault(FaultKind::kStuck).ActiveFor(0, 1.5));
  EXPECT_EQ(c.fault(FaultKind::kDrop).every_n, 10);
  EXPECT_EQ(c.fault(FaultKind::kDelay).delay_s, 0.005);
  EXPECT_TRUE(c.fault(FaultKind::kSilence).ActiveFor(2, 3.2));
  EXPECT_TRUE(c.fault(FaultKind::kBadCrc).enabled);
  EXPECT_TRUE(c.fault(FaultKind::kRepeat).enabled);
}

TEST(EmulatorConfigTest, ErrorsNameFileKeyAndExpectation) {
  // GIVEN a bad wheel index, a zero every_n, an unknown fault and a too long step
  const std::string wheel = Write("adcs_emu_wheel.yaml", kBase + "faults: {stuck: {wheel: 3}}\n");
  EXPECT_EQ(ErrorOf(wheel), wheel + ": key 'faults.stuck.wheel': expected -1 (all) or a wheel "
                                    "index 0..2, got '3'");
  const std::string every = Write("adcs_emu_every.yaml", kBase + "faults: {drop: {every_n: 0}}\n");
  EXPECT_EQ(ErrorOf(every), every + ": key 'faults.drop.every_n': expected an integer >= 1, got '0'");
  const std::string kind = Write("adcs_emu_kind.yaml", kBase + "faults: {melt: {}}\n");
  EXPECT_NE(ErrorOf(kind).find("key 'faults.melt': unknown key"), std::string::npos) << ErrorOf(kind);
  const std::string step = Write("adcs_emu_step.yaml",
      "wheel_emulator: {interface: vcan0, profile: x.yaml, step_s: 1, motion_period_s: 1, "
      "health_period_s: 1, command_timeout_s: 1}\n");
  EXPECT_EQ(ErrorOf(step), step + ": key 'wheel_emulator.step_s': expected a number in "
                                  "[1e-05, 0.1], got '1'");
}

}  // namespace
}  // namespace adcs::wheel
