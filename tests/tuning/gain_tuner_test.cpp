#include "adcs/tuning/gain_tuner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace adcs::tuning {
namespace {

const std::string kSource = ADCS_SOURCE_DIR;
const std::string kTuningScenario = kSource + "/deploy/tuning/tuning_nominal_20ms.yaml";
// [-] relative: the preset stores 10 significant digits, which sgn switching amplifies.
constexpr double kCostTol = 1e-5;

MultiStartOptions FewStarts(int threads) {
  MultiStartOptions o;
  o.starts = 4;
  o.seed = 1;
  o.threads = threads;
  o.max_evaluations = 60;
  return o;
}

TEST(GainTunerTest, TunedPdSmcIsNoWorseThanTableThree) {
  // GIVEN Table 3's PD-SMC preset and the coarse tuning scenario
  const auto base = control::LoadControllerConfig(kSource + "/deploy/controllers/pd_smc.yaml");
  const auto scenario = plant::LoadScenario(kTuningScenario);
  const double table3_cost = Evaluate(base, scenario).cost_eq30;
  // WHEN 4 random starts of 60 evaluations tune it within Table 2's bands
  const auto space = ParameterSpace::TableTwo(base.law);
  const TuningOutcome out = TuneGains(base, scenario, space, FewStarts(0));
  // THEN the tuned cost is no worse than Table 3's, and the gains lie in the bands
  EXPECT_LE(out.best_metrics.cost_eq30, table3_cost);
  EXPECT_TRUE(space.Contains(space.FromGains(out.best.gains)));
  EXPECT_EQ(out.best.name, "pd_smc_tuned");

  // AND the preset written and read back reproduces that cost
  const auto dir = std::filesystem::temp_directory_path() / "adcs_gain_tuner_test";
  std::filesystem::create_directories(dir);
  const std::string yaml = (dir / "pd_smc_tuned.yaml").string();
  SaveControllerConfig(out.best, yaml, TunedPresetComment(out, scenario, space, FewStarts(0)));
  const auto reread = control::LoadControllerConfig(yaml);
  EXPECT_NEAR(Evaluate(reread, scenario).cost_eq30, out.best_metrics.cost_eq30,
              kCostTol * out.best_metrics.cost_eq30);
  // AND the log has a header and one row per start
  const std::string log = (dir / "starts.csv").string();
  WriteStartLog(log, space, out.starts);
  std::ifstream f(log);
  std::string line;
  int lines = 0;
  while (std::getline(f, line)) ++lines;
  EXPECT_EQ(lines, 1 + 4);
}

TEST(GainTunerTest, SameSeedSameGainsOnOneOrTwoThreads) {
  // GIVEN PD-SMC modified in the tuning scenario, 3 short starts
  const auto base =
      control::LoadControllerConfig(kSource + "/deploy/controllers/pd_smc_modified.yaml");
  const auto scenario = plant::LoadScenario(kTuningScenario);
  const auto space = ParameterSpace::TableTwo(base.law);
  MultiStartOptions o = FewStarts(1);
  o.starts = 3;
  o.max_evaluations = 25;
  // WHEN tuned on one thread and on two
  const TuningOutcome one = TuneGains(base, scenario, space, o);
  o.threads = 2;
  const TuningOutcome two = TuneGains(base, scenario, space, o);
  // THEN every start and the result are identical
  for (std::size_t k = 0; k < one.starts.size(); ++k) {
    EXPECT_EQ(one.starts[k].optimum, two.starts[k].optimum);
    EXPECT_EQ(one.starts[k].cost, two.starts[k].cost);
  }
  EXPECT_EQ(one.best.gains.kp, two.best.gains.kp);
  EXPECT_EQ(one.best.gains.alpha, two.best.gains.alpha);
}

TEST(GainTunerTest, SgnLawDependsOnlyOnNormalisedGains) {
  // GIVEN Table 3's PD-SMC modified (sgn) and the same law with K_P, K_D doubled and K_m
  // scaled by 2^(1−α), which keeps K_P/K_D and K_m·K_D^(α−1)
  const auto a = control::LoadControllerConfig(kSource + "/deploy/controllers/pd_smc_modified.yaml");
  auto b = a;
  b.gains.kp *= 2.0;
  b.gains.kd *= 2.0;
  b.gains.k *= std::pow(2.0, 1.0 - a.gains.alpha);
  const auto scenario = plant::LoadScenario(kTuningScenario);
  // WHEN both run THEN eq. (30) agrees to round-off: the optimum is a family, not a point
  const double ca = Evaluate(a, scenario).cost_eq30;
  EXPECT_NEAR(Evaluate(b, scenario).cost_eq30, ca, 1e-6 * ca);
  // AND the normalised gains agree
  EXPECT_NEAR(Normalise(a.law, a.gains).effective_reaching_gain,
              Normalise(b.law, b.gains).effective_reaching_gain, 1e-12);
}

TEST(GainTunerTest, MismatchedSpaceIsRejected) {
  // GIVEN a PD-SMC preset and a PD^β-SMC space WHEN tuned THEN it throws naming both laws
  const auto base = control::LoadControllerConfig(kSource + "/deploy/controllers/pd_smc.yaml");
  const auto scenario = plant::LoadScenario(kTuningScenario);
  try {
    TuneGains(base, scenario, ParameterSpace::TableTwo(control::LawKind::kPdBetaSmc),
              FewStarts(1));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "parameter space is for pd_beta_smc, preset 'pd_smc' is pd_smc");
  }
}

}  // namespace
}  // namespace adcs::tuning
