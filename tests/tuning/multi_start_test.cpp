#include "adcs/tuning/multi_start.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace adcs::tuning {
namespace {

constexpr double kArgTol = 1e-3;  // [-] distance of the found minimum from the true one

// Rosenbrock's valley shifted so that its minimum sits at (1.5, 2.25) inside the bands.
double ShiftedRosenbrock(const std::vector<double>& x) {
  const double a = x[0] - 0.5, b = x[1] - 1.25;
  return 100.0 * (b - a * a) * (b - a * a) + (1.0 - a) * (1.0 - a);
}

MultiStartOptions PreciseOptions(int starts, int threads) {
  MultiStartOptions o;
  o.starts = starts;
  o.threads = threads;
  o.seed = 7;
  o.max_evaluations = 3000;
  o.xtol_rel = 1e-10;
  o.ftol_rel = 1e-14;
  return o;
}

TEST(MultiStartTest, FindsShiftedRosenbrockMinimumInsideBands) {
  // GIVEN Rosenbrock's function with its minimum at (1.5, 2.25), bands [-2, 3] x [-1, 4]
  const ObjectiveFactory factory = [] { return Objective(ShiftedRosenbrock); };
  // WHEN 8 random starts run
  const auto results = RunMultiStart(factory, {-2.0, -1.0}, {3.0, 4.0}, PreciseOptions(8, 2));
  // THEN the best start sits on the minimum
  const StartResult& best = Best(results);
  EXPECT_NEAR(best.optimum[0], 1.5, kArgTol);
  EXPECT_NEAR(best.optimum[1], 2.25, kArgTol);
  EXPECT_LT(best.cost, 1e-8);
  ASSERT_EQ(results.size(), 8u);
  for (std::size_t k = 0; k < results.size(); ++k) EXPECT_EQ(results[k].index, static_cast<int>(k));
}

TEST(MultiStartTest, NeverEvaluatesOutsideTheBands) {
  // GIVEN a quadratic whose unconstrained minimum (5, -5) lies outside [0, 1] x [0, 1]
  const std::vector<double> lo{0.0, 0.0}, hi{1.0, 1.0};
  const ObjectiveFactory factory = [&] {
    return Objective([&](const std::vector<double>& x) {
      for (std::size_t i = 0; i < x.size(); ++i) {
        if (x[i] < lo[i] || x[i] > hi[i]) throw std::runtime_error("evaluated outside the bands");
      }
      return (x[0] - 5.0) * (x[0] - 5.0) + (x[1] + 5.0) * (x[1] + 5.0);
    });
  };
  // WHEN the multi-start runs
  const auto results = RunMultiStart(factory, lo, hi, PreciseOptions(6, 2));
  // THEN no evaluation left the bands (the objective would have thrown) and the best is the
  // nearest corner (1, 0)
  const StartResult& best = Best(results);
  EXPECT_NEAR(best.optimum[0], 1.0, kArgTol);
  EXPECT_NEAR(best.optimum[1], 0.0, kArgTol);
}

TEST(MultiStartTest, SameSeedGivesSameResultForAnyThreadCount) {
  // GIVEN the same seed and problem, run on 1 and on 3 threads
  const ObjectiveFactory factory = [] { return Objective(ShiftedRosenbrock); };
  MultiStartOptions o = PreciseOptions(9, 1);
  o.max_evaluations = 80;  // stop early so that the runs differ from start to start
  const auto one = RunMultiStart(factory, {-2.0, -1.0}, {3.0, 4.0}, o);
  o.threads = 3;
  const auto three = RunMultiStart(factory, {-2.0, -1.0}, {3.0, 4.0}, o);
  // THEN every start is identical, bit for bit
  ASSERT_EQ(one.size(), three.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(one[k].start, three[k].start);
    EXPECT_EQ(one[k].optimum, three[k].optimum);
    EXPECT_EQ(one[k].cost, three[k].cost);
    EXPECT_EQ(one[k].evaluations, three[k].evaluations);
  }
}

TEST(MultiStartTest, StartPointsDependOnSeedAndIndexAndStayInBounds) {
  // GIVEN bands and two seeds
  const std::vector<double> lo{0.0, 1.0, 0.5}, hi{10.0, 20.0, 2.5};
  // WHEN start points are drawn
  const auto a = StartPoint(1, 0, lo, hi);
  // THEN they repeat for the same (seed, index), differ otherwise, and lie in the bands
  EXPECT_EQ(a, StartPoint(1, 0, lo, hi));
  EXPECT_NE(a, StartPoint(2, 0, lo, hi));
  EXPECT_NE(a, StartPoint(1, 1, lo, hi));
  for (int k = 0; k < 200; ++k) {
    const auto x = StartPoint(3, k, lo, hi);
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_GE(x[i], lo[i]);
      EXPECT_LT(x[i], hi[i]);
    }
  }
}

TEST(MultiStartTest, NonFiniteCostIsReplacedByFailedCost) {
  // GIVEN an objective that always returns NaN
  const ObjectiveFactory factory = [] {
    return Objective([](const std::vector<double>&) { return std::nan(""); });
  };
  MultiStartOptions o;
  o.starts = 2;
  o.max_evaluations = 10;
  // WHEN it runs THEN the cost reported is kFailedCost, not NaN
  const auto results = RunMultiStart(factory, {0.0}, {1.0}, o);
  EXPECT_EQ(Best(results).cost, kFailedCost);
}

TEST(MultiStartTest, RejectsInvertedBandsWithMessage) {
  // GIVEN a band whose lower bound exceeds its upper bound
  const ObjectiveFactory factory = [] { return Objective(ShiftedRosenbrock); };
  // WHEN it runs THEN it throws naming the problem
  try {
    RunMultiStart(factory, {0.0, 2.0}, {1.0, 1.0}, MultiStartOptions{});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "each lower bound must be < upper");
  }
}

TEST(MultiStartTest, ObjectiveExceptionIsRethrown) {
  // GIVEN an objective that throws
  const ObjectiveFactory factory = [] {
    return Objective([](const std::vector<double>&) -> double {
      throw std::runtime_error("plant exploded");
    });
  };
  MultiStartOptions o;
  o.starts = 4;
  o.threads = 2;
  // WHEN it runs THEN the exception reaches the caller after the pool stops
  try {
    RunMultiStart(factory, {0.0}, {1.0}, o);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "plant exploded");
  }
}

}  // namespace
}  // namespace adcs::tuning
