#include "adcs/tuning/parameter_space.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace adcs::tuning {
namespace {

using control::LawKind;

constexpr double kGainTol = 1e-12;  // [-] round trip of a gain

std::vector<std::string> Names(const ParameterSpace& s) {
  std::vector<std::string> n;
  for (const auto& b : s.bands()) n.push_back(b.name);
  return n;
}

TEST(ParameterSpaceTest, OrdersParametersAsSectionThreeThree) {
  // GIVEN each law WHEN its Table 2 space is built THEN the parameters are the paper's
  using V = std::vector<std::string>;
  EXPECT_EQ(Names(ParameterSpace::TableTwo(LawKind::kPdSmc)), (V{"kp", "kd", "k"}));
  EXPECT_EQ(Names(ParameterSpace::TableTwo(LawKind::kPdBetaSmc)), (V{"kp", "kd", "k", "beta"}));
  EXPECT_EQ(Names(ParameterSpace::TableTwo(LawKind::kPdSmcModified)),
            (V{"kp", "kd", "k", "alpha"}));
  EXPECT_EQ(Names(ParameterSpace::TableTwo(LawKind::kPdBetaSmcModified)),
            (V{"kp", "kd", "k", "beta", "alpha"}));
}

TEST(ParameterSpaceTest, BandsAreTableTwos) {
  // GIVEN PD^β-SMC modified, the law with every parameter
  const auto s = ParameterSpace::TableTwo(LawKind::kPdBetaSmcModified);
  // THEN K_P in [0, 10], K_D in [1, 20], K_mf in [0.5, 2.5], β in [0.5, 0.99], α in [0.05, 0.95]
  EXPECT_EQ(s.lower(), (std::vector<double>{0.0, 1.0, 0.5, 0.5, 0.05}));
  EXPECT_EQ(s.upper(), (std::vector<double>{10.0, 20.0, 2.5, 0.99, 0.95}));
  // AND PD-SMC's K_D starts at 0.1 (the law divides by it), K at 0
  const auto p = ParameterSpace::TableTwo(LawKind::kPdSmc);
  EXPECT_EQ(p.lower(), (std::vector<double>{0.0, 0.1, 0.0}));
  EXPECT_EQ(p.upper(), (std::vector<double>{10.0, 20.0, 2.5}));
}

TEST(ParameterSpaceTest, GainsRoundTripAndFixedKdIsHeld) {
  // GIVEN PD-SMC modified with K_D fixed at 10
  const auto s = ParameterSpace::TableTwo(LawKind::kPdSmcModified, 10.0);
  ASSERT_EQ(s.size(), 3u);
  // WHEN a search vector is mapped to gains and back
  const control::LawGains g = s.ToGains({2.5, 0.2, 0.6}, {});
  // THEN K_D is the fixed value and the vector is recovered
  EXPECT_DOUBLE_EQ(g.kd, 10.0);
  EXPECT_DOUBLE_EQ(g.alpha, 0.6);
  const auto x = s.FromGains(g);
  ASSERT_EQ(x.size(), 3u);
  EXPECT_NEAR(x[0], 2.5, kGainTol);
  EXPECT_NEAR(x[1], 0.2, kGainTol);
  EXPECT_TRUE(s.Contains(x));
  EXPECT_FALSE(s.Contains({11.0, 0.2, 0.6}));
}

TEST(ParameterSpaceTest, RejectsNonPositiveFixedKdAndWrongSize) {
  // GIVEN K_D fixed at 0 WHEN the space is built THEN it throws saying why
  try {
    ParameterSpace::TableTwo(LawKind::kPdSmc, 0.0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "fixed K_D must be positive, got 0.000000");
  }
  // GIVEN a search vector of the wrong size THEN ToGains throws naming both sizes
  const auto s = ParameterSpace::TableTwo(LawKind::kPdSmc);
  try {
    s.ToGains({1.0}, {});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "search vector has 1 entries, the space has 3");
  }
}

TEST(ParameterSpaceTest, NormalisedGainsOfPowerRateLaw) {
  // GIVEN K_P 2, K_D 4, K_m 0.5, α 0.5
  control::LawGains g;
  g.kp = 2.0;
  g.kd = 4.0;
  g.k = 0.5;
  g.alpha = 0.5;
  // THEN λ = 0.5 and K_m K_D^(α−1) = 0.5 / 2 = 0.25; for PD-SMC the reaching gain is K itself
  const auto n = Normalise(LawKind::kPdSmcModified, g);
  EXPECT_NEAR(n.kp_over_kd, 0.5, kGainTol);
  EXPECT_NEAR(n.effective_reaching_gain, 0.25, kGainTol);
  EXPECT_NEAR(Normalise(LawKind::kPdSmc, g).effective_reaching_gain, 0.5, kGainTol);
}

}  // namespace
}  // namespace adcs::tuning
