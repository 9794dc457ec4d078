// Appendix B's disturbance: the window, the bounds, the hold period and the seed.
#include "adcs/plant/disturbance.h"

#include <gtest/gtest.h>

namespace adcs::plant {
namespace {

DisturbanceConfig PaperDisturbance(double hold_period_s) {
  DisturbanceConfig c;
  c.enabled = true;
  c.hold_period_s = hold_period_s;
  c.seed = 42;
  return c;
}

TEST(UniformDisturbanceTest, ZeroOutsideWindowAndBoundedInside) {
  UniformDisturbance d(PaperDisturbance(1e-3));
  Eigen::Vector3d max_abs = Eigen::Vector3d::Zero();
  for (long k = 0; k <= 200000; ++k) {
    const double t = static_cast<double>(k) * 1e-3;
    const Eigen::Vector3d T = d.At(t);
    if (t < 60.0 - 1e-6 || t > 120.0 + 1e-6) {
      ASSERT_TRUE(T.isZero()) << "t = " << t;
    } else {
      ASSERT_TRUE((T.cwiseAbs().array() <= Eigen::Array3d(5.0, 12.0, 7.0)).all());
      max_abs = max_abs.cwiseMax(T.cwiseAbs());
    }
  }
  // The draws fill the band: the largest of 60 000 uniform draws is within 0.1 % of the bound.
  EXPECT_GT(max_abs(0), 4.99);
  EXPECT_GT(max_abs(1), 11.98);
  EXPECT_GT(max_abs(2), 6.99);
}

TEST(UniformDisturbanceTest, HeldForTheHoldPeriod) {
  UniformDisturbance d(PaperDisturbance(0.1));
  const Eigen::Vector3d first = d.At(60.0);
  EXPECT_EQ(d.At(60.05), first);
  EXPECT_EQ(d.At(60.099), first);
  EXPECT_NE(d.At(60.1), first);
}

TEST(UniformDisturbanceTest, SameSeedSameTorquesOtherSeedOthers) {
  UniformDisturbance a(PaperDisturbance(1e-3)), b(PaperDisturbance(1e-3));
  DisturbanceConfig other = PaperDisturbance(1e-3);
  other.seed = 43;
  UniformDisturbance c(other);
  EXPECT_EQ(a.At(61.0), b.At(61.0));
  EXPECT_NE(a.At(61.001), c.At(61.001));
}

TEST(UniformDisturbanceTest, DisabledIsZero) {
  DisturbanceConfig c = PaperDisturbance(1e-3);
  c.enabled = false;
  UniformDisturbance d(c);
  EXPECT_TRUE(d.At(90.0).isZero());
}

}  // namespace
}  // namespace adcs::plant
