#include "adcs/wheel/profile/wheel_profile.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "adcs/config/yaml_reader.h"

namespace adcs::wheel {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string ErrorOf(const std::string& path) {
  try {
    LoadWheelProfile(path);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(WheelProfileTest, LoadsCommittedProfiles) {
  // GIVEN the committed profiles WHEN loaded THEN torque and speed modes with Table 1 values
  const WheelProfile t = LoadWheelProfile(ADCS_DEPLOY_DIR "/wheels/torque_mode.yaml");
  EXPECT_EQ(t.mode, WheelMode::kTorque);
  EXPECT_EQ(t.torque_limit_nm, 1.0);
  EXPECT_EQ(t.time_constant_s, 0.1);
  EXPECT_EQ(t.rotor_inertia_kgm2, 0.7259e-4);
  const WheelProfile s = LoadWheelProfile(ADCS_DEPLOY_DIR "/wheels/speed_mode.yaml");
  EXPECT_EQ(s.mode, WheelMode::kSpeed);
  EXPECT_EQ(s.speed_loop_time_constant_s, 0.2);
}

TEST(WheelProfileTest, ErrorsNameFileKeyAndExpectation) {
  // GIVEN a profile with a bad mode THEN the message names file, key and the choices
  const std::string bad_mode = WriteTemp("adcs_bad_mode.yaml",
      "wheel_profile: {name: x, mode: current, torque_limit_nm: 1, rotor_inertia_kgm2: 1e-4, "
      "time_constant_s: 0.1}\n");
  EXPECT_EQ(ErrorOf(bad_mode), bad_mode + ": key 'wheel_profile.mode': expected one of [torque, "
                                          "speed], got 'current'");
  // GIVEN a torque limit the wire cannot carry THEN the range is named
  const std::string big = WriteTemp("adcs_big_limit.yaml",
      "wheel_profile: {name: x, mode: torque, torque_limit_nm: 5, rotor_inertia_kgm2: 1e-4, "
      "time_constant_s: 0.1}\n");
  EXPECT_EQ(ErrorOf(big), big + ": key 'wheel_profile.torque_limit_nm': expected a number in "
                                "[0, 3], got '5'");
  // GIVEN a missing inertia and a typo key THEN each is named
  const std::string missing = WriteTemp("adcs_missing.yaml",
      "wheel_profile: {name: x, mode: torque, torque_limit_nm: 1, time_constant_s: 0.1}\n");
  EXPECT_EQ(ErrorOf(missing), missing + ": key 'wheel_profile.rotor_inertia_kgm2': missing");
  const std::string typo = WriteTemp("adcs_typo.yaml",
      "wheel_profile: {name: x, mode: torque, torque_limit: 1, rotor_inertia_kgm2: 1e-4, "
      "time_constant_s: 0.1}\n");
  EXPECT_NE(ErrorOf(typo).find("torque_limit"), std::string::npos) << ErrorOf(typo);
  // GIVEN no file THEN its path is named
  EXPECT_EQ(ErrorOf("/nonexistent/p.yaml"), "/nonexistent/p.yaml: no such file");
}

}  // namespace
}  // namespace adcs::wheel
