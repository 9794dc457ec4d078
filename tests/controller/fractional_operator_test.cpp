// MakeFractionalOperator: parameter checks (message text), Reset, forms, and that Step and
// Reset never allocate (tests/support/allocation_counter counts global operator new).
#include "adcs/control/fractional/fractional_operator.h"

#include <gtest/gtest.h>

#include "allocation_counter.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>


namespace adcs::control {
namespace {

constexpr double kDt_s = 1e-3;

FractionalConfig Config(const FractionalMethod method, const FractionalForm form) {
  FractionalConfig c;
  c.method = method;
  c.form = form;
  c.memory_s = 0.5;
  return c;
}

// Every method × form × sign of the order: the operators all tests below must hold for.
struct Variant {
  FractionalConfig config;
  double order;
};
std::vector<Variant> AllVariants() {
  std::vector<Variant> v;
  for (const auto method : {FractionalMethod::kGrunwaldLetnikov, FractionalMethod::kOustaloup}) {
    for (const auto form : {FractionalForm::kRiemannLiouville, FractionalForm::kCaputo}) {
      for (const double order : {0.1065, -0.2587}) {
        v.push_back({Config(method, form), order});
      }
    }
  }
  return v;
}

Eigen::Vector3d Signal(const int k) {
  const double t = k * kDt_s;
  return {1.0 + std::sin(3.0 * t), 0.5 * t, -2.0 + std::cos(t)};
}

std::string MessageOf(const FractionalConfig& c, const double order, const double dt_s) {
  try {
    MakeFractionalOperator(c, order, dt_s);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

TEST(FractionalOperatorTest, RejectsOrdersOutsideTheOpenUnitIntervals) {
  // GIVEN a valid configuration
  const FractionalConfig c;
  // WHEN the order is 1.5, 1, -1, 0 or NaN THEN the message names the order and its range
  EXPECT_EQ(MessageOf(c, 1.5, kDt_s),
            "MakeFractionalOperator: fractional order must be in (-1, 0) or (0, 1), got 1.5");
  EXPECT_EQ(MessageOf(c, 1.0, kDt_s),
            "MakeFractionalOperator: fractional order must be in (-1, 0) or (0, 1), got 1");
  EXPECT_EQ(MessageOf(c, -1.0, kDt_s),
            "MakeFractionalOperator: fractional order must be in (-1, 0) or (0, 1), got -1");
  EXPECT_EQ(MessageOf(c, 0.0, kDt_s),
            "MakeFractionalOperator: fractional order must be in (-1, 0) or (0, 1), got 0");
  EXPECT_EQ(MessageOf(c, std::numeric_limits<double>::quiet_NaN(), kDt_s),
            "MakeFractionalOperator: fractional order must be in (-1, 0) or (0, 1), got nan");
}

TEST(FractionalOperatorTest, RejectsBadSamplePeriod) {
  const FractionalConfig c;
  EXPECT_EQ(MessageOf(c, 0.5, 0.0),
            "MakeFractionalOperator: dt_s must be finite and > 0 [s], got 0");
  EXPECT_EQ(MessageOf(c, 0.5, -0.01),
            "MakeFractionalOperator: dt_s must be finite and > 0 [s], got -0.01");
  EXPECT_EQ(MessageOf(c, 0.5, std::numeric_limits<double>::infinity()),
            "MakeFractionalOperator: dt_s must be finite and > 0 [s], got inf");
}

TEST(FractionalOperatorTest, RejectsBadMemoryLength) {
  FractionalConfig c;
  c.memory_s = 0.0;
  EXPECT_EQ(MessageOf(c, 0.5, kDt_s),
            "MakeFractionalOperator: memory_s must be finite and > 0 [s], got 0");
  c.memory_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(MessageOf(c, 0.5, kDt_s),
            "MakeFractionalOperator: memory_s must be finite and > 0 [s], got nan");
  c.memory_s = 1e5;  // 10^8 samples at 1 ms
  EXPECT_EQ(MessageOf(c, 0.5, kDt_s),
            "MakeFractionalOperator: memory_s / dt_s = 1e+08 samples exceeds the limit 1e+07 "
            "(memory_s 100000 s, dt_s 0.001 s)");
}

TEST(FractionalOperatorTest, RejectsBadOustaloupBandAndOrder) {
  FractionalConfig c;
  c.method = FractionalMethod::kOustaloup;
  c.oustaloup_low_radps = 0.0;
  EXPECT_EQ(MessageOf(c, 0.5, kDt_s),
            "MakeFractionalOperator: oustaloup_low_radps must be finite and > 0 [rad/s], got 0");
  c.oustaloup_low_radps = 10.0;
  c.oustaloup_high_radps = 10.0;
  EXPECT_EQ(MessageOf(c, 0.5, kDt_s),
            "MakeFractionalOperator: oustaloup_high_radps must be finite and > "
            "oustaloup_low_radps (10) [rad/s], got 10");
  c.oustaloup_high_radps = 1e3;
  c.oustaloup_order = 0;
  EXPECT_EQ(MessageOf(c, 0.5, kDt_s),
            "MakeFractionalOperator: oustaloup_order must be in [1, 50], got 0");
  c.oustaloup_order = 51;
  EXPECT_EQ(MessageOf(c, 0.5, kDt_s),
            "MakeFractionalOperator: oustaloup_order must be in [1, 50], got 51");
}

TEST(FractionalOperatorTest, ChecksOnlyTheFieldsOfTheChosenMethod) {
  // GIVEN a Grünwald–Letnikov config with a nonsense Oustaloup band, and the reverse
  FractionalConfig gl;
  gl.oustaloup_low_radps = -1.0;
  FractionalConfig oustaloup;
  oustaloup.method = FractionalMethod::kOustaloup;
  oustaloup.memory_s = -1.0;
  // WHEN built THEN neither throws: the unused fields do not matter
  EXPECT_NE(MakeFractionalOperator(gl, 0.5, kDt_s), nullptr);
  EXPECT_NE(MakeFractionalOperator(oustaloup, 0.5, kDt_s), nullptr);
}

TEST(FractionalOperatorTest, MemoryShorterThanHalfASampleKeepsOneSample) {
  // GIVEN memory_s = 0.1 dt, rounded to 0 samples, so kept at L = 1
  FractionalConfig c;
  c.memory_s = 0.1 * kDt_s;
  const double order = 0.5;
  auto op = MakeFractionalOperator(c, order, kDt_s);
  // WHEN fed 1, 2, 3 THEN each output is dt^-order (f_n + w_1 f_{n-1}), w_1 = -order
  constexpr double kRoundingTol = 1e-12;  // relative, double rounding of a 2-term sum
  const double scale = std::pow(kDt_s, -order);
  EXPECT_NEAR(op->Step(Eigen::Vector3d::Constant(1.0))[0], scale, kRoundingTol * scale);
  EXPECT_NEAR(op->Step(Eigen::Vector3d::Constant(2.0))[1], scale * (2.0 - order),
              kRoundingTol * scale);
  EXPECT_NEAR(op->Step(Eigen::Vector3d::Constant(3.0))[2], scale * (3.0 - 2.0 * order),
              kRoundingTol * scale);
}

TEST(FractionalOperatorTest, ResetRestoresTheInitialBehaviour) {
  for (const Variant& v : AllVariants()) {
    SCOPED_TRACE(testing::Message() << "method " << static_cast<int>(v.config.method) << " form "
                                    << static_cast<int>(v.config.form) << " order " << v.order);
    // GIVEN an operator run over 1.5 windows of a non-trivial signal
    auto op = MakeFractionalOperator(v.config, v.order, kDt_s);
    std::vector<Eigen::Vector3d> first;
    for (int k = 0; k < 1500; ++k) {
      first.push_back(op->Step(Signal(k)));
    }
    // WHEN reset after a different signal and run again
    for (int k = 0; k < 700; ++k) {
      op->Step(Signal(k) * 3.0 + Eigen::Vector3d::Constant(5.0));
    }
    op->Reset();
    // THEN the outputs are bit-for-bit those of the first run
    for (int k = 0; k < 1500; ++k) {
      ASSERT_EQ(op->Step(Signal(k)), first[static_cast<std::size_t>(k)]) << "sample " << k;
    }
  }
}

TEST(FractionalOperatorTest, StepAndResetDoNotAllocate) {
  for (const Variant& v : AllVariants()) {
    SCOPED_TRACE(testing::Message() << "method " << static_cast<int>(v.config.method) << " form "
                                    << static_cast<int>(v.config.form) << " order " << v.order);
    // GIVEN a constructed operator
    auto op = MakeFractionalOperator(v.config, v.order, kDt_s);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    // WHEN stepped past the window and reset, with the allocation counter armed
    long allocations = 0;
    {
      const adcs::test_support::AllocationCounter counter;
      for (int k = 0; k < 1200; ++k) {
        sum += op->Step(Signal(k));
      }
      op->Reset();
      sum += op->Step(Signal(0));
      allocations = counter.count();
    }
    // THEN nothing was allocated (and the outputs were finite, so the loop did run)
    EXPECT_EQ(allocations, 0);
    EXPECT_TRUE(sum.allFinite());
  }
}

TEST(FractionalOperatorTest, TheAllocationCounterSeesAnAllocation) {
  // GIVEN the armed counter WHEN operator new is called (through a volatile pointer, so the
  // compiler cannot elide it) THEN it is counted: the test above can fail
  void* (*volatile allocate)(std::size_t) = &::operator new;
  long allocations = 0;
  {
    const adcs::test_support::AllocationCounter counter;
    void* p = allocate(64);
    allocations = counter.count();
    ::operator delete(p);
  }
  EXPECT_EQ(allocations, 1);
}

TEST(FractionalOperatorTest, CaputoAndRiemannLiouvilleIntegralsAreTheSame) {
  for (const auto method : {FractionalMethod::kGrunwaldLetnikov, FractionalMethod::kOustaloup}) {
    // GIVEN the same integral D^-0.5 in both forms
    auto rl =
        MakeFractionalOperator(Config(method, FractionalForm::kRiemannLiouville), -0.5, kDt_s);
    auto caputo = MakeFractionalOperator(Config(method, FractionalForm::kCaputo), -0.5, kDt_s);
    // WHEN fed a signal with f(0) != 0 THEN the outputs are identical (no initial-value term)
    for (int k = 0; k < 800; ++k) {
      ASSERT_EQ(rl->Step(Signal(k)), caputo->Step(Signal(k))) << "sample " << k;
    }
  }
}

TEST(FractionalOperatorTest, CaputoSubtractsTheFirstSampleSinceReset) {
  for (const auto method : {FractionalMethod::kGrunwaldLetnikov, FractionalMethod::kOustaloup}) {
    // GIVEN Caputo and RL derivatives of the same order
    auto rl =
        MakeFractionalOperator(Config(method, FractionalForm::kRiemannLiouville), 0.2587, kDt_s);
    auto caputo = MakeFractionalOperator(Config(method, FractionalForm::kCaputo), 0.2587, kDt_s);
    // WHEN the Caputo one gets f and the RL one f - f(0), also after a Reset with a new f(0)
    for (const double offset : {0.0, 7.0}) {
      caputo->Reset();
      rl->Reset();
      const Eigen::Vector3d f0 = Signal(0) + Eigen::Vector3d::Constant(offset);
      for (int k = 0; k < 800; ++k) {
        const Eigen::Vector3d f = Signal(k) + Eigen::Vector3d::Constant(offset);
        // THEN they agree exactly
        ASSERT_EQ(caputo->Step(f), rl->Step(f - f0)) << "sample " << k << " offset " << offset;
      }
    }
  }
}

}  // namespace
}  // namespace adcs::control
