// The shared pieces of the laws: error quaternion convention, switching functions, the
// power-rate term and the wheel command sign.
#include "adcs/control/sliding_mode.h"

#include <gtest/gtest.h>

#include <cmath>

namespace adcs::control {
namespace {

constexpr double kTol = 1e-12;

TEST(SlidingModeTest, ErrorIsBodyRelativeToReference) {
  // GIVEN the body rotated 0.2 rad about x from an identity reference, spinning at 0.1 rad/s
  const double half = 0.1;
  ControlInput in;
  in.q_IB << std::sin(half), 0.0, 0.0, std::cos(half);
  in.w_IB_B << 0.1, 0.0, 0.0;
  const Reference ref;
  // WHEN the consistent terms are computed
  const LawTerms t = ComputeLawTerms(in, ref, Eigen::Matrix3d::Identity(),
                                     SignConvention::kConsistent);
  // THEN q_e = sin(θ/2) x and ω_e = ω (both positive: the errors have the state's sign)
  EXPECT_NEAR(t.q_e.x(), std::sin(half), kTol);
  EXPECT_NEAR(t.w_e.x(), 0.1, kTol);
  // AND the literal reading has the opposite signs (eqs. 10, 11 as printed)
  const LawTerms literal = ComputeLawTerms(in, ref, Eigen::Matrix3d::Identity(),
                                           SignConvention::kPaperLiteral);
  EXPECT_NEAR(literal.q_e.x(), -std::sin(half), kTol);
  EXPECT_NEAR(literal.w_e.x(), -0.1, kTol);
}

TEST(SlidingModeTest, ErrorKinematicsMatrixIsEquation16) {
  const Eigen::Vector3d q(0.1, -0.2, 0.3);
  const Eigen::Matrix3d Q = ErrorKinematicsMatrix(q, 0.9);
  Eigen::Matrix3d expected;
  expected << 0.9, -0.3, -0.2, 0.3, 0.9, -0.1, 0.2, 0.1, 0.9;
  EXPECT_TRUE(Q.isApprox(expected, kTol));
}

TEST(SlidingModeTest, SignAndSaturationSwitching) {
  const Eigen::Vector3d S(0.5, -0.01, 0.0);
  const SwitchingFunction sgn{SwitchingKind::kSign, 0.1};
  const SwitchingFunction sat{SwitchingKind::kSaturation, 0.1};
  EXPECT_EQ(sgn(S), Eigen::Vector3d(1.0, -1.0, 0.0));
  EXPECT_TRUE(sat(S).isApprox(Eigen::Vector3d(1.0, -0.1, 0.0), kTol));
}

TEST(SlidingModeTest, PowerRateTermIsSignedPower) {
  const SwitchingFunction sgn{SwitchingKind::kSign, 0.1};
  const Eigen::Vector3d r = PowerRateTerm(Eigen::Vector3d(4.0, -9.0, 0.0), 0.5, sgn);
  EXPECT_TRUE(r.isApprox(Eigen::Vector3d(2.0, -3.0, 0.0), kTol));
}

TEST(SlidingModeTest, WheelCommandReversesTheDemandInTheConsistentConvention) {
  const Eigen::Vector3d demand(0.1, -0.2, 0.3);
  EXPECT_EQ(WheelCommandFor(demand, SignConvention::kConsistent), -demand);
  EXPECT_EQ(WheelCommandFor(demand, SignConvention::kPaperLiteral), demand);
}

}  // namespace
}  // namespace adcs::control
