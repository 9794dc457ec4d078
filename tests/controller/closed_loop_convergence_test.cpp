// Every preset with Table 3's gains brings Table 1's satellite to rest at the desired attitude
// in the nominal case, and the chattering ranking the paper reports holds.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "adcs/control/controller_config.h"
#include "adcs/offline/closed_loop.h"
#include "adcs/plant/scenario.h"

namespace adcs {
namespace {

const std::string kDeploy = std::string(ADCS_SOURCE_DIR) + "/deploy/";

plant::Metrics RunPreset(const std::string& preset, const std::string& scenario = "nominal",
                         control::SignConvention convention = control::SignConvention::kConsistent) {
  const plant::Scenario sc = plant::LoadScenario(kDeploy + "scenarios/" + scenario + ".yaml");
  control::ControllerConfig c = control::LoadControllerConfig(kDeploy + "controllers/" + preset + ".yaml");
  c.convention = convention;
  const auto law = control::MakeLaw(c, offline::ReferenceOf(sc), sc.control_period_s);
  return offline::RunClosedLoop(sc, *law);
}

// One run per preset, shared by the tests below.
const plant::Metrics& Nominal(const std::string& preset) {
  static std::map<std::string, plant::Metrics> cache;
  auto it = cache.find(preset);
  if (it == cache.end()) it = cache.emplace(preset, RunPreset(preset)).first;
  return it->second;
}

class ConvergenceTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ConvergenceTest, ReachesDesiredAttitudeAndRestWithinTheRun) {
  // GIVEN Table 1's initial state, Table 3's gains, WHEN the 200 s nominal case runs
  const plant::Metrics& m = Nominal(GetParam());
  // THEN the attitude and rate errors vanish, the 2 % settling time is well inside the run,
  // every axis reached the sliding surface, and the wheels only moved momentum around.
  constexpr double kFinalAngleTol_deg = 0.01;
  constexpr double kFinalRateTol_radps = 1e-4;
  constexpr double kSettleLimit_s = 60.0;
  constexpr double kMomentumTol_nms = 1e-6;
  EXPECT_LT(m.final_attitude_error_deg, kFinalAngleTol_deg);
  EXPECT_LT(m.final_rate_error_radps, kFinalRateTol_radps);
  ASSERT_TRUE(m.settling_time_2pct_s.happened()) << m.settling_time_2pct_s.why_not;
  EXPECT_LT(*m.settling_time_2pct_s.t_s, kSettleLimit_s);
  ASSERT_TRUE(m.reaching_time_s.happened()) << m.reaching_time_s.why_not;
  EXPECT_GT(*m.reaching_time_s.t_s, 0.0);
  EXPECT_LT(m.max_momentum_drift_nms, kMomentumTol_nms);
}

INSTANTIATE_TEST_SUITE_P(TableThreePresets, ConvergenceTest,
                         ::testing::Values("pd_smc", "pd_smc_sat", "pd_smc_modified",
                                           "pd_smc_modified_sat", "pd_beta_smc", "pd_beta_smc_sat",
                                           "pd_beta_smc_modified", "pd_beta_smc_modified_sat"));

TEST(ChatteringTest, PowerRateLawChattersLessThanSignPdSmc) {
  EXPECT_LT(Nominal("pd_smc_modified").chattering_per_s, 0.1 * Nominal("pd_smc").chattering_per_s);
  EXPECT_LT(Nominal("pd_beta_smc_modified").chattering_per_s,
            0.1 * Nominal("pd_beta_smc").chattering_per_s);
}

TEST(ChatteringTest, SaturationChattersLessThanSign) {
  EXPECT_LT(Nominal("pd_smc_sat").chattering_per_s, 0.1 * Nominal("pd_smc").chattering_per_s);
  EXPECT_LT(Nominal("pd_beta_smc_sat").chattering_per_s,
            0.1 * Nominal("pd_beta_smc").chattering_per_s);
  // Saturation also buys a large cut in control effort (Table 4: 309.7 → 17.09).
  EXPECT_LT(Nominal("pd_smc_sat").control_effort_n2m2s,
            0.2 * Nominal("pd_smc").control_effort_n2m2s);
}

TEST(SignConventionTest, LiteralReadingAlsoConvergesButDiffers) {
  // The literal signs double the gyroscopic term instead of cancelling it; at Table 1's rates
  // that term is small, so PD-SMC still converges, along another trajectory.
  const plant::Metrics literal =
      RunPreset("pd_smc", "nominal", control::SignConvention::kPaperLiteral);
  EXPECT_LT(literal.final_attitude_error_deg, 0.01);
  EXPECT_NE(literal.control_effort_n2m2s, Nominal("pd_smc").control_effort_n2m2s);
}

}  // namespace
}  // namespace adcs
