// Sensor faults at plant_sim's output: what each kind does to the published sample, and the
// scenario key that configures them (bad entries refused naming file and key).
#include "adcs/plant/sensor_fault.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "adcs/config/yaml_reader.h"
#include "adcs/plant/scenario.h"

namespace adcs::plant {
namespace {

using ::testing::HasSubstr;

const QuatXyzw kQ{0.5, 0.5, 0.5, 0.5};
const Eigen::Vector3d kW{0.02, -0.07, 0.05};

SensorFault Fault(SensorFaultKind kind, SensorChannel channel, Eigen::Vector3d value = {0, 0, 0}) {
  SensorFault f;
  f.kind = kind;
  f.channel = channel;
  f.start_s = 1.0;
  f.duration_s = 0.2;
  f.value_B = value;
  return f;
}

TEST(SensorFaultTest, OutsideTheWindowTheTrueSampleGoesOut) {
  SensorFaultInjector inj({Fault(SensorFaultKind::kNan, SensorChannel::kAttitude)});
  for (double t : {0.0, 0.99, 1.2, 5.0}) {
    const SensorSample s = inj.Apply(t, kQ, kW);
    EXPECT_EQ(s.q_IB, kQ);
    EXPECT_EQ(s.w_IB_B, kW);
    EXPECT_TRUE(s.attitude_published && s.rate_published);
    EXPECT_FALSE(s.corrupted || s.invalid());
  }
  EXPECT_EQ(inj.corrupted_samples(), 0U);
}

TEST(SensorFaultTest, NanMakesTheChannelInvalidAndOnlyThatChannel) {
  SensorFaultInjector inj({Fault(SensorFaultKind::kNan, SensorChannel::kBodyRate)});
  const SensorSample s = inj.Apply(1.1, kQ, kW);
  EXPECT_TRUE(s.w_IB_B.array().isNaN().all());
  EXPECT_EQ(s.q_IB, kQ);
  EXPECT_TRUE(s.invalid() && s.corrupted);
  EXPECT_TRUE(s.rate_invalid);
  EXPECT_FALSE(s.attitude_invalid);  // the attitude of this instant is still usable
  EXPECT_EQ(inj.invalid_samples(), 1U);
}

TEST(SensorFaultTest, FrozenRepeatsTheLastValueBeforeTheWindow) {
  SensorFaultInjector inj({Fault(SensorFaultKind::kFrozen, SensorChannel::kAttitude)});
  const QuatXyzw before{0.0, 0.0, 0.0, 1.0};
  inj.Apply(0.99, before, kW);
  const SensorSample s = inj.Apply(1.1, kQ, kW);
  EXPECT_EQ(s.q_IB, before);
  EXPECT_EQ(s.w_IB_B, kW);
  EXPECT_TRUE(s.corrupted);
  EXPECT_FALSE(s.invalid());  // valid-looking: the controller can only ride through it
}

TEST(SensorFaultTest, SpikeHitsTheFirstSampleOfTheWindowOnlyBiasEverySample) {
  const Eigen::Vector3d dw{0.5, 0.0, 0.0};
  SensorFaultInjector spike({Fault(SensorFaultKind::kSpike, SensorChannel::kBodyRate, dw)});
  EXPECT_EQ(spike.Apply(1.0, kQ, kW).w_IB_B, kW + dw);
  EXPECT_EQ(spike.Apply(1.1, kQ, kW).w_IB_B, kW);
  SensorFaultInjector bias({Fault(SensorFaultKind::kBias, SensorChannel::kBodyRate, dw)});
  EXPECT_EQ(bias.Apply(1.0, kQ, kW).w_IB_B, kW + dw);
  EXPECT_EQ(bias.Apply(1.1, kQ, kW).w_IB_B, kW + dw);
  EXPECT_EQ(bias.corrupted_samples(), 2U);
}

TEST(SensorFaultTest, AttitudeBiasIsABodyRotationOfTheGivenAngle) {
  const Eigen::Vector3d phi_B{0.0, 0.0, 0.1};  // 0.1 rad about body z
  SensorFaultInjector inj({Fault(SensorFaultKind::kBias, SensorChannel::kAttitude, phi_B)});
  const SensorSample s = inj.Apply(1.1, kQ, kW);
  EXPECT_NEAR(s.q_IB.norm(), 1.0, 1e-12);
  const Eigen::Quaterniond delta = ToEigen(kQ).conjugate() * ToEigen(s.q_IB);
  EXPECT_NEAR(Eigen::AngleAxisd(delta).angle(), 0.1, 1e-12);
}

TEST(SensorFaultTest, DropoutWithholdsTheChannel) {
  SensorFaultInjector inj({Fault(SensorFaultKind::kDropout, SensorChannel::kAttitude)});
  const SensorSample s = inj.Apply(1.1, kQ, kW);
  EXPECT_FALSE(s.attitude_published);
  EXPECT_TRUE(s.rate_published);
  EXPECT_TRUE(s.corrupted);
}

std::string ScenarioWith(const std::string& faults) {
  std::ifstream in(std::string(ADCS_SOURCE_DIR) + "/deploy/scenarios/nominal.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("adcs_sensor_faults_" + std::to_string(std::hash<std::string>{}(faults)) +
                             ".yaml")).string();
  std::ofstream(path) << text << "sensor_faults:\n" << faults;
  return path;
}

TEST(SensorFaultScenarioTest, TheKeyIsReadInOrder) {
  const Scenario s = LoadScenario(ScenarioWith(
      "  - {kind: nan, channel: attitude, start_s: 10, duration_s: 0.2}\n"
      "  - {kind: bias, channel: body_rate, start_s: 20, duration_s: 1, value: [0.1, 0, 0]}\n"));
  ASSERT_EQ(s.sensor_faults.size(), 2U);
  EXPECT_EQ(s.sensor_faults[0].kind, SensorFaultKind::kNan);
  EXPECT_EQ(s.sensor_faults[1].channel, SensorChannel::kBodyRate);
  EXPECT_EQ(s.sensor_faults[1].value_B, Eigen::Vector3d(0.1, 0, 0));
}

TEST(SensorFaultScenarioTest, BadEntriesNameTheFileAndTheKey) {
  const auto error = [](const std::string& faults) {
    const std::string path = ScenarioWith(faults);
    try {
      LoadScenario(path);
    } catch (const config::ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr(path));
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("  - {kind: melt, channel: attitude, start_s: 1, duration_s: 1}\n"),
              HasSubstr("sensor_faults[0].kind"));
  EXPECT_THAT(error("  - {kind: bias, channel: attitude, start_s: 1, duration_s: 1}\n"),
              HasSubstr("sensor_faults[0].value"));
  EXPECT_THAT(error("  - {kind: nan, channel: attitude, start_s: 1, duration_s: 1, value: [1, 0, 0]}\n"),
              HasSubstr("only spike and bias take a value"));
  EXPECT_THAT(error("  - {kind: nan, channel: attitude, start_s: 500, duration_s: 1}\n"),
              HasSubstr("sensor_faults[0].start_s"));
  EXPECT_THAT(error("  - {kind: nan, channel: gps, start_s: 1, duration_s: 1}\n"),
              HasSubstr("sensor_faults[0].channel"));
}

}  // namespace
}  // namespace adcs::plant
