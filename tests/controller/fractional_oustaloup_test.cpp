// Oustaloup's recursive approximation, streamed: steady-state sinusoid gain ω^order and phase
// order·π/2 inside the band, closed forms, and agreement with the full-memory reference.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <ostream>
#include <vector>

#include "adcs/control/fractional/fractional_operator.h"
#include "adcs/control/fractional/full_memory_grunwald_letnikov.h"
#include "adcs/control/fractional/oustaloup_design.h"

namespace adcs::control {
namespace {

// Steady-state sinusoid, band [1e−3, 1e3] rad/s, N = 5, 0.2 ≤ ω ≤ 10 rad/s: the fit's ripple is
// ≤ 0.4 % in gain and ≤ 0.6° in phase (FRACTIONAL.md); allowed:
constexpr double kGainRelTol = 0.01;   // relative to ω^order
constexpr double kPhaseTol_deg = 1.0;  // from order·90°
// Closed forms for t in [100 dt, 10 s] (well inside 1/wh … 1/wb): measured < 1 % at 1 and 10 s.
constexpr double kInBandRelTol = 0.02;
// RL D^β 1 = t^−β/Γ(1−β) is the hardest (for β = 0.9 it decays nearly as 1/t): measured ≤ 9 %.
constexpr double kStepResponseRelTol = 0.10;

FractionalConfig Oustaloup(const FractionalForm form = FractionalForm::kRiemannLiouville) {
  FractionalConfig c;
  c.method = FractionalMethod::kOustaloup;
  c.form = form;
  c.oustaloup_low_radps = 1e-3;
  c.oustaloup_high_radps = 1e3;
  c.oustaloup_order = 5;
  return c;
}

struct Case {
  double order;
  double dt_s;
};
void PrintTo(const Case& c, std::ostream* os) {
  *os << "order " << c.order << ", dt " << c.dt_s << " s";
}
class OustaloupTest : public testing::TestWithParam<Case> {};

TEST_P(OustaloupTest, SinusoidInSteadyStateHasGainOmegaToTheOrderAndPhaseOrderTimes90Deg) {
  const double order = GetParam().order;
  const double dt = GetParam().dt_s;
  const Eigen::Vector3d w_radps{0.2, 1.0, 10.0};  // one frequency per axis
  // GIVEN the operator fed sin(ω t) on each axis for 200 s
  auto op = MakeFractionalOperator(Oustaloup(), order, dt);
  const auto steps = static_cast<int>(std::lround(200.0 / dt));
  const auto fit_from = static_cast<int>(std::lround(100.0 / dt));
  const auto fit_stride = static_cast<int>(std::lround(1e-2 / dt));  // fit every 10 ms
  // WHEN y is fitted over the last 100 s as a sin + b cos + c0 + c1 t + c2 t² per axis (the
  // polynomial absorbs the slow transient of the poles near wb)
  std::vector<Eigen::Matrix<double, 5, 5>> normal(3, Eigen::Matrix<double, 5, 5>::Zero());
  std::vector<Eigen::Matrix<double, 5, 1>> rhs(3, Eigen::Matrix<double, 5, 1>::Zero());
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const Eigen::Vector3d y = op->Step((w_radps * t).array().sin().matrix());
    if (k < fit_from || k % fit_stride != 0) continue;
    const double s = (t - 150.0) / 50.0;  // centred, scaled time for conditioning
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Matrix<double, 5, 1> basis{std::sin(w_radps[axis] * t),
                                              std::cos(w_radps[axis] * t), 1.0, s, s * s};
      normal[axis] += basis * basis.transpose();
      rhs[axis] += basis * y[axis];
    }
  }
  // THEN gain and phase match s^order at each ω
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Matrix<double, 5, 1> x = normal[axis].ldlt().solve(rhs[axis]);
    const double gain = std::hypot(x[0], x[1]);
    const double phase_deg = std::atan2(x[1], x[0]) * 180.0 / std::numbers::pi;
    const double w = w_radps[axis];
    EXPECT_NEAR(gain, std::pow(w, order), kGainRelTol * std::pow(w, order)) << "w = " << w;
    EXPECT_NEAR(phase_deg, order * 90.0, kPhaseTol_deg) << "w = " << w;
  }
}

TEST_P(OustaloupTest, MatchesClosedFormsInsideTheBand) {
  const double order = GetParam().order;
  const double b = std::abs(order);
  const double dt = GetParam().dt_s;
  // GIVEN the operator fed (t, 1, 0)
  auto op = MakeFractionalOperator(Oustaloup(), order, dt);
  const auto steps = static_cast<int>(std::lround(10.0 / dt)) + 1;
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const Eigen::Vector3d y = op->Step(Eigen::Vector3d{t, 1.0, 0.0});
    // WHEN t is 100 dt (0.1 or 1 s), 1 or 10 s THEN y matches the closed forms
    if (k != 100 && k != std::lround(1.0 / dt) && k != steps - 1) continue;
    if (order > 0) {
      const double d_t = std::pow(t, 1 - b) / std::tgamma(2 - b);
      const double d_1 = std::pow(t, -b) / std::tgamma(1 - b);
      EXPECT_NEAR(y[0], d_t, kInBandRelTol * d_t) << "D^b t at t = " << t;
      EXPECT_NEAR(y[1], d_1, kStepResponseRelTol * d_1) << "RL D^b 1 at t = " << t;
    } else {
      const double i_t = std::pow(t, 1 + b) / std::tgamma(2 + b);
      const double i_1 = std::pow(t, b) / std::tgamma(1 + b);
      EXPECT_NEAR(y[0], i_t, kInBandRelTol * i_t) << "D^-b t at t = " << t;
      EXPECT_NEAR(y[1], i_1, kInBandRelTol * i_1) << "D^-b 1 at t = " << t;
    }
    EXPECT_EQ(y[2], 0.0);
  }
}

TEST_P(OustaloupTest, AgreesWithTheFullMemoryReferenceOnASmoothSignal) {
  const double order = GetParam().order;
  const double dt = GetParam().dt_s;
  // GIVEN Oustaloup and the full-memory GL reference, both Caputo (RL for integrals)
  auto op = MakeFractionalOperator(Oustaloup(FractionalForm::kCaputo), order, dt);
  FullMemoryGrunwaldLetnikov reference(order, dt, FractionalForm::kCaputo);
  // WHEN fed a smooth signal with f(0) != 0 for 5000 samples (5 s or 50 s; the reference is
  // O(n²))
  constexpr double kAgreementTol = 0.02;  // of max |reference| from t = 1 s on
  constexpr int steps = 5001;
  std::vector<double> diff, ref;
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const Eigen::Vector3d f{std::cos(0.5 * t) + 0.5 * std::sin(2.0 * t + 1.0), std::exp(-0.2 * t),
                            0.1 * t};
    const Eigen::Vector3d y = op->Step(f);
    const Eigen::Vector3d r = reference.Step(f);
    if (t >= 1.0) {
      diff.push_back((y - r).cwiseAbs().maxCoeff());
      ref.push_back(r.cwiseAbs().maxCoeff());
    }
  }
  // THEN they agree within 2 % of the reference's size
  const double scale = *std::max_element(ref.begin(), ref.end());
  EXPECT_LT(*std::max_element(diff.begin(), diff.end()), kAgreementTol * scale);
}

INSTANTIATE_TEST_SUITE_P(TableThreeAndMore, OustaloupTest,
                         testing::Values(Case{0.2587, 1e-3}, Case{-0.2587, 1e-3},
                                         Case{0.1065, 1e-3}, Case{-0.1065, 1e-3}, Case{0.5, 1e-3},
                                         Case{-0.5, 1e-3}, Case{0.9, 1e-3}, Case{-0.9, 1e-3},
                                         Case{0.2587, 1e-2}, Case{-0.1065, 1e-2}, Case{0.5, 1e-2},
                                         Case{-0.9, 1e-2}));

// The recommended preset (FRACTIONAL.md): band [1e−5, 1e3] rad/s, N = 7, at 1 kHz and 100 Hz.
FractionalConfig Recommended(const FractionalForm form = FractionalForm::kRiemannLiouville) {
  FractionalConfig c = Oustaloup(form);
  c.oustaloup_low_radps = 1e-5;
  c.oustaloup_order = 7;
  return c;
}
// Over the paper's 200 s run, Table 3 orders: measured ≤ 0.09 % (FRACTIONAL.md); allowed:
constexpr double kRecommendedRelTol = 0.003;

class OustaloupRecommendedTest : public testing::TestWithParam<Case> {};

TEST_P(OustaloupRecommendedTest, StaysOnTheClosedFormsOverTwoHundredSeconds) {
  const double b = GetParam().order;
  const double dt = GetParam().dt_s;
  // GIVEN D^β and D^−β with the recommended preset
  auto derivative = MakeFractionalOperator(Recommended(), b, dt);
  auto integral = MakeFractionalOperator(Recommended(), -b, dt);
  const auto steps = static_cast<int>(std::lround(200.0 / dt)) + 1;
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    // WHEN fed t and 1 for 200 s
    const Eigen::Vector3d d = derivative->Step(Eigen::Vector3d{t, 0.0, 0.0});
    const Eigen::Vector3d i = integral->Step(Eigen::Vector3d{1.0, 0.0, 0.0});
    // THEN at t = 10, 100 and 200 s both are on their closed forms
    if (k != std::lround(10.0 / dt) && k != std::lround(100.0 / dt) && k != steps - 1) continue;
    const double d_t = std::pow(t, 1 - b) / std::tgamma(2 - b);
    const double i_1 = std::pow(t, b) / std::tgamma(1 + b);
    EXPECT_NEAR(d[0], d_t, kRecommendedRelTol * d_t) << "D^b t at t = " << t;
    EXPECT_NEAR(i[0], i_1, kRecommendedRelTol * i_1) << "D^-b 1 at t = " << t;
  }
}

// D^β_C e^−t = −t^(1−β) E_{1,2−β}(−t) ~ t^(1−β) Σ_{k≥1} (−t)^−k / Γ(2−β−k) for large t; the
// leading term −t^−β/Γ(1−β) is the slowly decaying initial-value term. Four terms: the next
// one is below 1e−4 relative for t ≥ 10 s.
double CaputoOfExpAsymptotic(const double t, const double b) {
  double sum = 0.0;
  for (int k = 1; k <= 4; ++k) {
    sum += std::pow(-t, -k) / std::tgamma(2.0 - b - k);
  }
  return std::pow(t, 1.0 - b) * sum;
}

TEST_P(OustaloupRecommendedTest, CaputoInitialValueTermDecaysInsteadOfFreezing) {
  const double b = GetParam().order;
  const double dt = GetParam().dt_s;
  // GIVEN Caputo D^β with the recommended preset, fed e^−t (f(0) = 1, then gone)
  auto caputo = MakeFractionalOperator(Recommended(FractionalForm::kCaputo), b, dt);
  const auto steps = static_cast<int>(std::lround(200.0 / dt)) + 1;
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const double y = caputo->Step(Eigen::Vector3d::Constant(std::exp(-t)))[0];
    // WHEN t = 10, 100, 200 s THEN it follows the decaying asymptote (a short window would
    // freeze it at its value at t = L dt instead: see GrunwaldLetnikovTest)
    if (k != std::lround(10.0 / dt) && k != std::lround(100.0 / dt) && k != steps - 1) continue;
    const double exact = CaputoOfExpAsymptotic(t, b);
    EXPECT_NEAR(y, exact, kRecommendedRelTol * std::abs(exact)) << "t = " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(TableThree, OustaloupRecommendedTest,
                         testing::Values(Case{0.2587, 1e-3}, Case{0.1065, 1e-3},
                                         Case{0.2587, 1e-2}, Case{0.1065, 1e-2}));

TEST(OustaloupDesignTest, FollowsFomconOustapp) {
  // GIVEN order 0.5, band [0.01, 100], N = 2 (5 pairs)
  const OustaloupDesign d = DesignOustaloup(0.5, 0.01, 100.0, 2);
  // THEN zero_k = wb (wh/wb)^((k+N+(1−α)/2)/(2N+1)), pole_k with (1+α)/2, gain wh^α
  constexpr double kRelTol = 1e-12;
  ASSERT_EQ(d.zeros_radps.size(), 5u);
  ASSERT_EQ(d.poles_radps.size(), 5u);
  for (int k = -2; k <= 2; ++k) {
    const double zero = 0.01 * std::pow(1e4, (k + 2 + 0.25) / 5.0);
    const double pole = 0.01 * std::pow(1e4, (k + 2 + 0.75) / 5.0);
    EXPECT_NEAR(d.zeros_radps[static_cast<std::size_t>(k + 2)], zero, kRelTol * zero);
    EXPECT_NEAR(d.poles_radps[static_cast<std::size_t>(k + 2)], pole, kRelTol * pole);
  }
  EXPECT_NEAR(d.gain, 10.0, kRelTol * 10.0);
}

TEST(OustaloupDesignTest, TustinKeepsTheDcGainOfEachSection) {
  // GIVEN (s + 2)/(s + 5) at dt = 10 ms WHEN mapped THEN H(z = 1) = 2/5 and the pole is stable
  const FirstOrderSection s = TustinSection(2.0, 5.0, 1e-2, false);
  constexpr double kRelTol = 1e-12;
  EXPECT_NEAR((s.b0 + s.b1) / (1.0 + s.a1), 0.4, kRelTol);
  EXPECT_LT(std::abs(s.a1), 1.0);
}

}  // namespace
}  // namespace adcs::control
