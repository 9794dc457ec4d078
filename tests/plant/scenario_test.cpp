// Scenario files: the shipped ones load; bad ones are refused naming file, key and expectation.
#include "adcs/plant/scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "adcs/config/yaml_reader.h"
#include "adcs/plant/scenario_plant.h"

namespace adcs::plant {
namespace {

using ::testing::HasSubstr;

const std::string kScenarioDir = std::string(ADCS_SOURCE_DIR) + "/deploy/scenarios/";

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Writes a shipped scenario with one regex substitution to a temporary file, returns its path.
std::string ScenarioWith(const std::string& file, const std::string& pattern,
                         const std::string& replacement) {
  const std::string text =
      std::regex_replace(ReadFile(kScenarioDir + file), std::regex(pattern), replacement);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("adcs_scenario_" + std::to_string(std::hash<std::string>{}(text)) +
                             ".yaml")).string();
  std::ofstream(path) << text;
  return path;
}

std::string NominalWith(const std::string& pattern, const std::string& replacement) {
  return ScenarioWith("nominal.yaml", pattern, replacement);
}

std::string LoadError(const std::string& path) {
  try {
    LoadScenario(path);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ScenarioTest, ShippedScenariosLoadWithTableOneValues) {
  for (const auto& entry : std::filesystem::directory_iterator(kScenarioDir)) {
    SCOPED_TRACE(entry.path().string());
    const Scenario s = LoadScenario(entry.path().string());
    EXPECT_EQ(s.initial.q_IB(), Eigen::Vector4d(0.5, 0.5, 0.5, 0.5));
    EXPECT_EQ(s.initial.w_IB_B(), Eigen::Vector3d(0.02, -0.07, 0.05));
    EXPECT_EQ(s.plant.J0_B.diagonal(), Eigen::Vector3d(50, 75, 100));
    EXPECT_EQ(s.duration_s, 200.0);
  }
  const Scenario d = LoadScenario(kScenarioDir + "disturbance.yaml");
  EXPECT_TRUE(d.disturbance.enabled);
  EXPECT_EQ(d.disturbance.bound_nm, Eigen::Vector3d(5, 12, 7));
  EXPECT_EQ(LoadScenario(kScenarioDir + "inertia60.yaml").inertia_step.delta, 0.6);
}

TEST(ScenarioTest, MissingKeyIsNamed) {
  const std::string path = NominalWith("duration_s: 200.0\n", "");
  EXPECT_EQ(LoadError(path), path + ": key 'duration_s': missing");
}

TEST(ScenarioTest, WrongTypeIsNamed) {
  const std::string path = NominalWith("wheel_time_constant_s: 0.1", "wheel_time_constant_s: fast");
  EXPECT_EQ(LoadError(path), path + ": key 'plant.wheel_time_constant_s': expected a finite "
                                    "number, got 'fast'");
}

TEST(ScenarioTest, NegativeStepIsRefused) {
  const std::string path = NominalWith("plant_step_s: 0.001", "plant_step_s: -0.001");
  EXPECT_EQ(LoadError(path), path + ": key 'plant_step_s': expected a positive number, got "
                                    "'-0.001'");
}

TEST(ScenarioTest, UnknownKeyAndBadQuaternionAndPeriodAreRefused) {
  EXPECT_THAT(LoadError(NominalWith("duration_s:", "duration: 1\nduration_s:")),
              HasSubstr("key 'duration': unknown key"));
  EXPECT_THAT(LoadError(NominalWith("q_IB: \\[0.5, 0.5, 0.5, 0.5\\]", "q_IB: [1, 1, 0, 0]")),
              HasSubstr("key 'initial.q_IB': expected a unit quaternion [x, y, z, w]"));
  EXPECT_THAT(LoadError(NominalWith("q_IB: \\[0.5, 0.5, 0.5, 0.5\\]", "q_IB: [1, 0, 0]")),
              HasSubstr("key 'initial.q_IB': expected a list of 4 numbers, got a list of 3"));
  EXPECT_THAT(LoadError(NominalWith("duration_s:", "control_period_s: 0.0015\nduration_s:")),
              HasSubstr("key 'control_period_s': expected a whole multiple of plant_step_s"));
  EXPECT_EQ(LoadError("/nonexistent/x.yaml"), "/nonexistent/x.yaml: no such file");
}

std::string SetRateError(const std::string& path, double rate_hz) {
  Scenario s = LoadScenario(path);
  try {
    s.SetControlRate(rate_hz);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ScenarioTest, TheControlPeriodIsTheToolsUnlessTheFileStatesOne) {
  // GIVEN nominal.yaml, which states no control period: the law every plant step until a
  // tool sets its rate, and any rate that divides the steps and the run is taken.
  const std::string nominal = kScenarioDir + "nominal.yaml";
  Scenario s = LoadScenario(nominal);
  EXPECT_FALSE(s.control_period_from_file);
  EXPECT_EQ(s.control_period_s, s.plant_step_s);
  s.SetControlRate(100.0);
  EXPECT_EQ(s.control_period_s, 0.01);
  EXPECT_EQ(s.ControlPeriods(), 20000);
  // WHEN a file states 1 ms THEN 1 kHz is taken and 100 Hz is refused, naming file and key.
  const std::string stated = NominalWith("duration_s:", "control_period_s: 0.001\nduration_s:");
  EXPECT_EQ(SetRateError(stated, 1000.0), "no error");
  EXPECT_THAT(SetRateError(stated, 100.0),
              HasSubstr(stated + ": key 'control_period_s': 0.001 s (1000 Hz) disagrees with "
                        "--rate-hz 100 (control period 0.01 s)"));
  // A rate whose period is not a whole number of plant steps, or of periods in the run.
  EXPECT_THAT(SetRateError(nominal, 300.0),
              HasSubstr("key 'plant_step_s': --rate-hz 300 (control period 0.00333333 s) is not "
                        "a whole number of plant steps"));
  EXPECT_THAT(SetRateError(NominalWith("duration_s: 200.0", "duration_s: 200.008"), 125.0),
              HasSubstr("no error"));
  EXPECT_THAT(SetRateError(NominalWith("duration_s: 200.0", "duration_s: 200.004"), 125.0),
              HasSubstr("key 'duration_s': 200.004 s is not a whole number of control periods"));
}

TEST(ScenarioTest, ValuesPastTheirPhysicalBoundsAreRefused) {
  EXPECT_THAT(LoadError(NominalWith("plant_step_s: 0.001", "plant_step_s: 0.5")),
              HasSubstr("key 'plant_step_s': expected at most 0.1 s"));
  EXPECT_THAT(LoadError(NominalWith("wheel_time_constant_s: 0.1", "wheel_time_constant_s: 0.0005")),
              HasSubstr("key 'plant_step_s': expected at most plant.wheel_time_constant_s"));
  EXPECT_THAT(LoadError(NominalWith("wheel_torque_limit_nm: 1.0", "wheel_torque_limit_nm: 1000")),
              HasSubstr("key 'plant.wheel_torque_limit_nm': expected at most 100 N m"));
  EXPECT_THAT(LoadError(NominalWith("\\[50.0, 75.0, 100.0\\]", "[50.0, 75.0, 1e9]")),
              HasSubstr("key 'plant.inertia_kgm2': expected three numbers in (0, 1e6] kg m^2"));
}

TEST(ScenarioTest, EventsAfterTheEndOfTheRunAreRefused) {
  // A disturbance or an inertia step the run never reaches would be ignored without a word.
  EXPECT_THAT(LoadError(ScenarioWith("disturbance.yaml", "duration_s: 200.0", "duration_s: 50.0")),
              HasSubstr("key 'disturbance.start_s': expected a time before the end of the run"));
  EXPECT_THAT(LoadError(ScenarioWith("disturbance.yaml", "duration_s: 200.0", "duration_s: 100.0")),
              HasSubstr("key 'disturbance.end_s': expected a time within the run"));
  EXPECT_THAT(LoadError(ScenarioWith("inertia40.yaml", "duration_s: 200.0", "duration_s: 100.0")),
              HasSubstr("key 'inertia_step.time_s': expected a time before the end of the run"));
}

TEST(ScenarioPlantTest, InertiaStepSeenByThePlantAtItsTime) {
  Scenario s = LoadScenario(kScenarioDir + "inertia40.yaml");
  s.duration_s = 1.0;
  s.inertia_step.time_s = 0.5;
  ScenarioPlant plant(s);
  while (plant.time_s() < 0.5 - 1e-9) {
    EXPECT_EQ(plant.InertiaNow(), s.plant.J0_B);
    plant.Advance(Eigen::Vector3d::Zero());
  }
  EXPECT_TRUE(plant.InertiaNow().isApprox(1.4 * s.plant.J0_B));
}

}  // namespace
}  // namespace adcs::plant
