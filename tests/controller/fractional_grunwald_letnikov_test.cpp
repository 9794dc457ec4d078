// Grünwald–Letnikov: the full-memory reference against closed forms, and the short-memory
// (real-time) operator against the reference, its tail bound, and its window effects.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <ostream>
#include <vector>

#include "adcs/control/fractional/fractional_operator.h"
#include "adcs/control/fractional/full_memory_grunwald_letnikov.h"
#include "adcs/control/fractional/grunwald_letnikov_weights.h"

namespace adcs::control {
namespace {

// Grünwald–Letnikov is first-order accurate: on these closed forms the relative error at t is
// c dt / t with c = β(1 ∓ β)/2 ≤ 0.86 for β < 1 (measured, FRACTIONAL.md). We allow c = 1.
constexpr double kFirstOrderCoefficient = 1.0;
// Rounding of sums of up to 10^4 terms [relative to the largest term's scale].
constexpr double kRoundingRelTol = 1e-11;

using Signal = std::function<Eigen::Vector3d(double t)>;

template <typename Op>
std::vector<Eigen::Vector3d> RunOperator(Op& op, const Signal& f, const double dt,
                                         const int steps) {
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < steps; ++k) {
    out.push_back(op.Step(f(k * dt)));
  }
  return out;
}

FractionalConfig ShortMemory(const double memory_s, const FractionalForm form) {
  FractionalConfig c;
  c.method = FractionalMethod::kGrunwaldLetnikov;
  c.form = form;
  c.memory_s = memory_s;
  return c;
}

struct Case {
  double beta;
  double dt_s;
};
void PrintTo(const Case& c, std::ostream* os) {
  *os << "beta " << c.beta << ", dt " << c.dt_s << " s";
}
class GrunwaldLetnikovClosedFormTest : public testing::TestWithParam<Case> {};

TEST_P(GrunwaldLetnikovClosedFormTest, FullMemoryMatchesClosedFormsToFirstOrder) {
  const double b = GetParam().beta;
  const double dt = GetParam().dt_s;
  // GIVEN the full-memory reference for D^β and D^−β over 2000 samples
  FullMemoryGrunwaldLetnikov derivative(b, dt);
  FullMemoryGrunwaldLetnikov integral(-b, dt);
  // WHEN fed (t, 1, 0) and (1, t, 0)
  const auto d = RunOperator(
      derivative,
      [](double t) {
        return Eigen::Vector3d{t, 1.0, 0.0};
      },
      dt, 2000);
  const auto i = RunOperator(
      integral,
      [](double t) {
        return Eigen::Vector3d{1.0, t, 0.0};
      },
      dt, 2000);
  // THEN from t = 100 dt on, each is within c dt / t of its closed form
  for (std::size_t k = 100; k < d.size(); ++k) {
    const double t = static_cast<double>(k) * dt;
    const double tol = kFirstOrderCoefficient * dt / t;
    const double d_t = std::pow(t, 1 - b) / std::tgamma(2 - b);  // D^β t
    const double d_1 = std::pow(t, -b) / std::tgamma(1 - b);     // RL D^β 1
    const double i_1 = std::pow(t, b) / std::tgamma(1 + b);      // D^−β 1
    const double i_t = std::pow(t, 1 + b) / std::tgamma(2 + b);  // D^−β t
    ASSERT_NEAR(d[k][0], d_t, tol * d_t) << "D^b t at t = " << t;
    ASSERT_NEAR(d[k][1], d_1, tol * d_1) << "RL D^b 1 at t = " << t;
    ASSERT_NEAR(i[k][0], i_1, tol * i_1) << "D^-b 1 at t = " << t;
    ASSERT_NEAR(i[k][1], i_t, tol * i_t) << "D^-b t at t = " << t;
  }
}

TEST_P(GrunwaldLetnikovClosedFormTest, ShortMemoryEqualsFullMemoryInsideTheWindow) {
  const double b = GetParam().beta;
  const double dt = GetParam().dt_s;
  const Signal f = [](double t) {
    return Eigen::Vector3d{std::sin(2.0 * t) + 0.3, t * t, std::exp(-t)};
  };
  for (const double order : {b, -b}) {
    // GIVEN a window of L = 1500 samples and the reference
    auto bounded = MakeFractionalOperator(ShortMemory(1500 * dt, FractionalForm::kRiemannLiouville),
                                          order, dt);
    FullMemoryGrunwaldLetnikov reference(order, dt);
    // WHEN both run for L + 1 samples THEN they agree to rounding
    const auto y = RunOperator(*bounded, f, dt, 1501);
    const auto r = RunOperator(reference, f, dt, 1501);
    for (std::size_t k = 0; k < y.size(); ++k) {
      const double scale = std::pow(dt, -order) * (1.0 + r[k].cwiseAbs().maxCoeff());
      ASSERT_LT((y[k] - r[k]).cwiseAbs().maxCoeff(), kRoundingRelTol * scale)
          << "order " << order << " sample " << k;
    }
  }
}

TEST_P(GrunwaldLetnikovClosedFormTest, ShortMemoryErrorStaysWithinTheTailBound) {
  const double b = GetParam().beta;
  const double dt = GetParam().dt_s;
  constexpr int kWindow = 400;  // L [samples]
  constexpr int kSteps = 3 * kWindow;
  constexpr double kBound = 1.5;  // sup |f| of the signal below
  const Signal f = [](double t) {
    return Eigen::Vector3d{std::cos(0.3 * t) + 0.5, -1.5 * std::cos(t), 1.0};
  };
  for (const double order : {b, -b}) {
    // GIVEN the bounded operator and the reference
    auto bounded = MakeFractionalOperator(
        ShortMemory(kWindow * dt, FractionalForm::kRiemannLiouville), order, dt);
    FullMemoryGrunwaldLetnikov reference(order, dt);
    const auto y = RunOperator(*bounded, f, dt, kSteps);
    const auto r = RunOperator(reference, f, dt, kSteps);
    // WHEN past the window THEN |error| ≤ sup|f| dt^−order Σ_{k=L+1}^{n} |w_k|, the dropped
    // terms; and the bound is not vacuous: the constant axis uses most of it
    const std::vector<double> w = GrunwaldLetnikovWeights(order, kSteps);
    double tail = 0.0;
    for (int n = kWindow + 1; n < kSteps; ++n) {
      tail += std::abs(w[static_cast<std::size_t>(n)]);
      const double bound = kBound * std::pow(dt, -order) * tail;
      const auto k = static_cast<std::size_t>(n);
      const double rounding = kRoundingRelTol * kBound * std::pow(dt, -order);
      ASSERT_LE((y[k] - r[k]).cwiseAbs().maxCoeff(), bound + rounding)
          << "order " << order << " sample " << n;
      ASSERT_GT(std::abs(y[k][2] - r[k][2]), 0.5 * bound / kBound) << "order " << order;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(TableThreeAndMore, GrunwaldLetnikovClosedFormTest,
                         testing::Values(Case{0.2587, 1e-3}, Case{0.1065, 1e-3}, Case{0.5, 1e-3},
                                         Case{0.9, 1e-3}, Case{0.2587, 1e-2}, Case{0.1065, 1e-2},
                                         Case{0.5, 1e-2}, Case{0.9, 1e-2}));

TEST(GrunwaldLetnikovTest, ShortMemoryIntegralOfOneSaturatesAtTheWindowValue) {
  // GIVEN D^−β with β = 0.1065, dt = 10 ms, a 10 s window (L = 1000)
  constexpr double kBeta = 0.1065;
  constexpr double kDt_s = 1e-2;
  constexpr double kMemory_s = 10.0;
  auto op = MakeFractionalOperator(ShortMemory(kMemory_s, FractionalForm::kRiemannLiouville),
                                   -kBeta, kDt_s);
  // WHEN fed 1 for 30 s
  const auto y = RunOperator(
      *op, [](double) { return Eigen::Vector3d::Ones(); }, kDt_s, 3001);
  // THEN from t = L dt on it stays at (L dt)^β / Γ(1+β) instead of growing as t^β / Γ(1+β)
  const double saturation = std::pow(kMemory_s, kBeta) / std::tgamma(1 + kBeta);
  EXPECT_NEAR(y[1000][0], saturation, kFirstOrderCoefficient * kDt_s / kMemory_s * saturation);
  EXPECT_NEAR(y[3000][0], y[1000][0], kRoundingRelTol * saturation);
  const double exact_at_30s = std::pow(30.0, kBeta) / std::tgamma(1 + kBeta);
  EXPECT_GT(exact_at_30s - y[3000][0], 0.1 * saturation);  // 12 % short at t = 3 L dt
}

TEST(GrunwaldLetnikovTest, CaputoOfConstantIsZeroAndRiemannLiouvilleIsNot) {
  for (const double beta : {0.2587, 0.1065, 0.5, 0.9}) {
    constexpr double kDt_s = 1e-3;
    // GIVEN both forms of D^β with the whole run inside the window
    auto caputo = MakeFractionalOperator(ShortMemory(5.0, FractionalForm::kCaputo), beta, kDt_s);
    auto rl =
        MakeFractionalOperator(ShortMemory(5.0, FractionalForm::kRiemannLiouville), beta, kDt_s);
    // WHEN fed the constant 2.5 for 2 s
    const Signal constant = [](double) { return Eigen::Vector3d::Constant(2.5); };
    const auto c = RunOperator(*caputo, constant, kDt_s, 2001);
    const auto r = RunOperator(*rl, constant, kDt_s, 2001);
    // THEN Caputo is exactly 0 and RL is 2.5 t^−β / Γ(1−β) to first order
    for (std::size_t k = 0; k < c.size(); ++k) {
      ASSERT_EQ(c[k], Eigen::Vector3d::Zero()) << "beta " << beta << " sample " << k;
    }
    for (std::size_t k = 100; k < r.size(); ++k) {
      const double t = static_cast<double>(k) * kDt_s;
      const double exact = 2.5 * std::pow(t, -beta) / std::tgamma(1 - beta);
      ASSERT_NEAR(r[k][1], exact, kFirstOrderCoefficient * kDt_s / t * exact)
          << "beta " << beta << " t " << t;
    }
  }
}

TEST(GrunwaldLetnikovTest, ShortMemoryCaputoFreezesTheInitialValueTerm) {
  // GIVEN Caputo D^β (β = 0.1065, dt = 1 ms, window 1 s) of f = e^{−t/τ}, τ = 50 ms, which is
  // ~0 after 1 s: exactly D^β_C f → −f(0) t^−β / Γ(1−β), decaying slowly to 0
  constexpr double kBeta = 0.1065;
  constexpr double kDt_s = 1e-3;
  constexpr double kMemory_s = 1.0;
  const Signal f = [](double t) { return Eigen::Vector3d::Constant(std::exp(-t / 0.05)); };
  auto caputo =
      MakeFractionalOperator(ShortMemory(kMemory_s, FractionalForm::kCaputo), kBeta, kDt_s);
  auto rl = MakeFractionalOperator(ShortMemory(kMemory_s, FractionalForm::kRiemannLiouville), kBeta,
                                   kDt_s);
  FullMemoryGrunwaldLetnikov full_caputo(kBeta, kDt_s, FractionalForm::kCaputo);
  // WHEN run for 5 s
  const auto c = RunOperator(*caputo, f, kDt_s, 5001);
  const auto r = RunOperator(*rl, f, kDt_s, 5001);
  const auto full = RunOperator(full_caputo, f, kDt_s, 5001);
  // THEN the windowed Caputo output is frozen at −f(0) (L dt)^−β / Γ(1−β) from t = 2 s on …
  const double frozen = -std::pow(kMemory_s, -kBeta) / std::tgamma(1 - kBeta);
  constexpr double kFrozenRelTol = 2e-3;  // first-order GL error at t = L dt, plus e^{−20}
  EXPECT_NEAR(c[2000][0], frozen, kFrozenRelTol * std::abs(frozen));
  constexpr double kFrozenDriftTol = 1e-8;  // what is left of f after 1 s: e^{−20} dt^−β
  EXPECT_NEAR(c[5000][0], c[2000][0], kFrozenDriftTol);
  // … while the full-memory Caputo keeps decaying as −t^−β / Γ(1−β) …
  const double tail_5s = -std::pow(5.0, -kBeta) / std::tgamma(1 - kBeta);
  EXPECT_NEAR(full[5000][0], tail_5s, kFrozenRelTol * std::abs(tail_5s));
  EXPECT_GT(full[5000][0] - c[5000][0], 0.15 * std::abs(frozen));
  // … and the windowed RL form of the same signal has gone to 0
  constexpr double kDecayedTol = 1e-12;  // e^{−(5 − L dt)/τ} scale
  EXPECT_NEAR(r[5000][0], 0.0, kDecayedTol);
}

}  // namespace
}  // namespace adcs::control
