// The law registry is the one list the preset parser, the tuner and the report read: every law
// in it has its presets, parses with exactly its own gain keys, builds, and saves back the same.
#include "adcs/control/law_registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "adcs/config/yaml_reader.h"

namespace adcs::control {
namespace {

using ::testing::HasSubstr;

const std::string kPresets = std::string(ADCS_SOURCE_DIR) + "/deploy/controllers/";

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(LawRegistryTest, EveryLawIsFoundByNameAndHasItsKind) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < Laws().size(); ++i) {
    const LawInfo& law = Laws()[i];
    EXPECT_EQ(static_cast<std::size_t>(law.kind), i) << law.name << ": out of LawKind order";
    EXPECT_EQ(FindLaw(law.name), &law);
    EXPECT_EQ(&Info(law.kind), &law);
    EXPECT_EQ(LawName(law.kind), law.name);
    EXPECT_TRUE(names.insert(law.name).second) << law.name << " twice";
    // Every gain has a unit and a band inside what a preset may hold.
    for (const GainSpec& g : law.gains) {
      EXPECT_STRNE(g.unit, "") << law.name << "." << g.key;
      EXPECT_LT(g.lower, g.upper) << law.name << "." << g.key;
      EXPECT_GE(g.lower, 0.0) << law.name << "." << g.key;
    }
    // Every law has its reaching gain, the field the tuner's effective gain is built from.
    EXPECT_EQ(std::count_if(law.gains.begin(), law.gains.end(),
                            [](const GainSpec& g) { return g.member == &LawGains::k; }),
              1)
        << law.name;
  }
  EXPECT_EQ(FindLaw("pd_smc_typo"), nullptr);
}

TEST(LawRegistryTest, EachLawsPresetsParseBuildAndSaveBackTheSame) {
  for (const LawInfo& law : Laws()) {
    for (const std::string suffix : {"", "_sat"}) {
      const std::string path = kPresets + law.name + suffix + ".yaml";
      SCOPED_TRACE(path);
      const ControllerConfig c = LoadControllerConfig(path);
      EXPECT_EQ(c.law, law.kind);
      EXPECT_NE(MakeLaw(c, {}, 0.01), nullptr);
      const std::string saved =
          (std::filesystem::temp_directory_path() / ("adcs_registry_" + c.name + ".yaml")).string();
      SaveControllerConfig(c, saved);
      const ControllerConfig back = LoadControllerConfig(saved);
      for (const GainSpec& g : law.gains) EXPECT_EQ(back.gains.*g.member, c.gains.*g.member) << g.key;
    }
  }
}

TEST(LawRegistryTest, AnotherLawsGainKeyOrAnUnknownLawIsRefused) {
  // GIVEN pd_smc.yaml with PD-SMC modified's reaching gain key, or a law name not in the list
  const std::string text = ReadFile(kPresets + "pd_smc.yaml");
  const auto write = [](const std::string& name, const std::string& body) {
    const std::string p = (std::filesystem::temp_directory_path() / name).string();
    std::ofstream(p) << body;
    return p;
  };
  const auto error = [](const std::string& p) -> std::string {
    try {
      LoadControllerConfig(p);
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "no error";
  };
  const std::string km = write("adcs_registry_km.yaml",
                               std::regex_replace(text, std::regex("\n  k:"), "\n  km:"));
  EXPECT_THAT(error(km), HasSubstr("key 'gains.km': unknown key (known: kp, kd, k)"));
  const std::string law = write("adcs_registry_law.yaml",
                                std::regex_replace(text, std::regex("law: pd_smc"), "law: pd_x"));
  EXPECT_THAT(error(law), HasSubstr("key 'law': expected one of [pd_smc, pd_smc_modified, "
                                    "pd_beta_smc, pd_beta_smc_modified], got 'pd_x'"));
}

TEST(LawRegistryTest, AFractionalMemoryTooLongForThePeriodNamesThePresetAndItsBlock) {
  // GIVEN pd_beta_smc.yaml on Grünwald–Letnikov with 10^6 s of memory (10^9 samples at 1 ms)
  std::string text = ReadFile(kPresets + "pd_beta_smc.yaml");
  text = std::regex_replace(text, std::regex("method: oustaloup"), "method: grunwald_letnikov");
  text = std::regex_replace(text, std::regex("memory_s: [^ \n]*"), "memory_s: 1000000");
  const std::string path = (std::filesystem::temp_directory_path() / "adcs_long_memory.yaml").string();
  std::ofstream(path) << text;
  const ControllerConfig c = LoadControllerConfig(path);
  // WHEN the law is built for 1 ms THEN the error names the file and the key.
  try {
    MakeLaw(c, {}, 0.001);
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ": key 'fractional': memory_s / dt_s = 1e+09 samples "
                                           "exceeds the limit 1e+07"));
  }
}

}  // namespace
}  // namespace adcs::control
