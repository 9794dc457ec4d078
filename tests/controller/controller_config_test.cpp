// Controller presets: the shipped ones load with Table 3's gains; bad ones are refused with
// the file, the key and the expectation; Save then Load gives the same preset.
#include "adcs/control/controller_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "adcs/config/yaml_reader.h"

namespace adcs::control {
namespace {

using ::testing::HasSubstr;

const std::string kPresetDir = std::string(ADCS_SOURCE_DIR) + "/deploy/controllers/";

std::string WithEdit(const std::string& preset, const std::string& pattern,
                     const std::string& replacement) {
  std::ifstream in(kPresetDir + preset);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::string edited = std::regex_replace(text, std::regex(pattern), replacement);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("adcs_preset_" + std::to_string(std::hash<std::string>{}(edited)) +
                             ".yaml")).string();
  std::ofstream(path) << edited;
  return path;
}

std::string LoadError(const std::string& path) {
  try {
    LoadControllerConfig(path);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ControllerConfigTest, ShippedPresetsCarryTableThreeGains) {
  const ControllerConfig pd = LoadControllerConfig(kPresetDir + "pd_smc.yaml");
  EXPECT_EQ(pd.law, LawKind::kPdSmc);
  EXPECT_EQ(pd.gains.kp, 2.3997);
  EXPECT_EQ(pd.gains.kd, 12.452);
  EXPECT_EQ(pd.gains.k, 0.72617);
  EXPECT_EQ(pd.switching.kind, SwitchingKind::kSign);
  const ControllerConfig beta = LoadControllerConfig(kPresetDir + "pd_beta_smc_modified_sat.yaml");
  EXPECT_EQ(beta.law, LawKind::kPdBetaSmcModified);
  EXPECT_EQ(beta.gains.kd, 34.0124);
  EXPECT_EQ(beta.gains.beta, 0.1065);
  EXPECT_EQ(beta.switching.kind, SwitchingKind::kSaturation);
  for (const auto& entry : std::filesystem::directory_iterator(kPresetDir)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const ControllerConfig c = LoadControllerConfig(entry.path().string());
    EXPECT_NE(MakeLaw(c, Reference{}, 1e-3), nullptr);
  }
}

TEST(ControllerConfigTest, UnknownLawIsRefused) {
  const std::string path = WithEdit("pd_smc.yaml", "law: pd_smc", "law: pid");
  EXPECT_EQ(LoadError(path), path + ": key 'law': expected one of [pd_smc, pd_smc_modified, "
                                    "pd_beta_smc, pd_beta_smc_modified], got 'pid'");
}

TEST(ControllerConfigTest, MissingOrBadGainsAreRefused) {
  EXPECT_THAT(LoadError(WithEdit("pd_smc.yaml", "  k: 0.72617\n", "")),
              HasSubstr("key 'gains.k': missing"));
  EXPECT_THAT(LoadError(WithEdit("pd_smc.yaml", "kd: 12.452", "kd: 0")),
              HasSubstr("key 'gains.kd': expected a positive number, got '0'"));
  EXPECT_THAT(LoadError(WithEdit("pd_smc_modified.yaml", "alpha: 0.5", "alpha: 1.5")),
              HasSubstr("key 'gains.alpha': expected a number in"));
  EXPECT_THAT(LoadError(WithEdit("pd_beta_smc.yaml", "beta: 0.2587", "beta: x")),
              HasSubstr("key 'gains.beta': expected a finite number, got 'x'"));
  EXPECT_THAT(LoadError(WithEdit("pd_smc.yaml", "  k: 0.72617", "  k: 0.7\n  kf: 1")),
              HasSubstr("key 'gains.kf': unknown key"));
  EXPECT_THAT(LoadError(WithEdit("pd_beta_smc.yaml", "method: oustaloup", "method: fft")),
              HasSubstr("key 'fractional.method': expected one of [grunwald_letnikov, oustaloup]"));
}

TEST(ControllerConfigTest, SaveThenLoadGivesTheSamePreset) {
  ControllerConfig c = LoadControllerConfig(kPresetDir + "pd_beta_smc_modified.yaml");
  c.gains.kp = 1.234567891;
  c.fractional.method = FractionalMethod::kOustaloup;
  const std::string path = (std::filesystem::temp_directory_path() / "adcs_saved.yaml").string();
  SaveControllerConfig(c, path, "tuned\nby a test");
  const ControllerConfig back = LoadControllerConfig(path);
  EXPECT_EQ(back.law, c.law);
  EXPECT_EQ(back.gains.kp, c.gains.kp);
  EXPECT_EQ(back.gains.alpha, c.gains.alpha);
  EXPECT_EQ(back.gains.beta, c.gains.beta);
  EXPECT_EQ(back.fractional.method, FractionalMethod::kOustaloup);
  EXPECT_EQ(back.fractional.memory_s, c.fractional.memory_s);
  EXPECT_EQ(back.switching.kind, c.switching.kind);
}

}  // namespace
}  // namespace adcs::control
