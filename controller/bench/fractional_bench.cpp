// ns per Step (one 3-vector sample) of the bounded fractional operators: short-memory
// Grünwald–Letnikov with L = 1000, 10000 and 20000 samples, and Oustaloup with N = 5 and 7
// (2N + 1 sections; N = 7 is the recommended preset).
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>

#include "adcs/control/fractional/fractional_operator.h"

namespace {

using adcs::control::FractionalConfig;
using adcs::control::FractionalForm;
using adcs::control::FractionalMethod;

constexpr double kDt_s = 1e-3;
constexpr double kBeta = 0.2587;  // Table 3

void StepOperator(benchmark::State& state, const FractionalConfig& config) {
  auto op = adcs::control::MakeFractionalOperator(config, kBeta, kDt_s);
  // Fill the window first so every measured Step does the full sum.
  Eigen::Vector3d f{0.1, -0.2, 0.3};
  for (int k = 0; k < 30000; ++k) {
    benchmark::DoNotOptimize(op->Step(f));
  }
  for (auto _ : state) {
    f[0] = -f[0];
    benchmark::DoNotOptimize(op->Step(f));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_GrunwaldLetnikovStep(benchmark::State& state) {
  FractionalConfig c;
  c.method = FractionalMethod::kGrunwaldLetnikov;
  c.memory_s = static_cast<double>(state.range(0)) * kDt_s;  // L samples
  StepOperator(state, c);
}
BENCHMARK(BM_GrunwaldLetnikovStep)->ArgName("L")->Arg(1000)->Arg(10000)->Arg(20000);

void BM_CaputoGrunwaldLetnikovStep(benchmark::State& state) {
  FractionalConfig c;
  c.method = FractionalMethod::kGrunwaldLetnikov;
  c.form = FractionalForm::kCaputo;
  c.memory_s = static_cast<double>(state.range(0)) * kDt_s;
  StepOperator(state, c);
}
BENCHMARK(BM_CaputoGrunwaldLetnikovStep)->ArgName("L")->Arg(1000);

void BM_OustaloupStep(benchmark::State& state) {
  FractionalConfig c;
  c.method = FractionalMethod::kOustaloup;
  c.oustaloup_order = static_cast<int>(state.range(0));
  StepOperator(state, c);
}
BENCHMARK(BM_OustaloupStep)->ArgName("N")->Arg(5)->Arg(7);

}  // namespace
