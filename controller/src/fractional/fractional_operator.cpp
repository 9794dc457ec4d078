#include "adcs/control/fractional/fractional_operator.h"

#include <cmath>
#include <cstddef>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "caputo_form.h"
#include "oustaloup_filter.h"
#include "short_memory_grunwald_letnikov.h"

namespace adcs::control {

namespace {

/// Largest Grünwald–Letnikov window [samples]: 10^7 samples is 240 MB of buffers and about
/// 10 ms per step, far beyond any real-time use; a larger request is a units mistake.
constexpr double kMaxMemorySamples = 1e7;
/// Largest Oustaloup order N (2N + 1 sections); beyond it the sections only add rounding.
constexpr int kMaxOustaloupOrder = 50;

template <typename T>
std::string Str(const T& value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

[[noreturn]] void Fail(const std::string& what) {
  throw std::invalid_argument("MakeFractionalOperator: " + what);
}

std::size_t GrunwaldLetnikovSamples(const FractionalConfig& config, const double dt_s) {
  if (!std::isfinite(config.memory_s) || config.memory_s <= 0.0) {
    Fail("memory_s must be finite and > 0 [s], got " + Str(config.memory_s));
  }
  const double samples = std::round(config.memory_s / dt_s);
  if (samples > kMaxMemorySamples) {
    Fail("memory_s / dt_s = " + Str(samples) + " samples exceeds the limit " +
         Str(kMaxMemorySamples) + " (memory_s " + Str(config.memory_s) + " s, dt_s " + Str(dt_s) +
         " s)");
  }
  return samples < 1.0 ? 1 : static_cast<std::size_t>(samples);
}

void CheckOustaloup(const FractionalConfig& config) {
  const double low = config.oustaloup_low_radps;
  const double high = config.oustaloup_high_radps;
  if (!std::isfinite(low) || low <= 0.0) {
    Fail("oustaloup_low_radps must be finite and > 0 [rad/s], got " + Str(low));
  }
  if (!std::isfinite(high) || high <= low) {
    Fail("oustaloup_high_radps must be finite and > oustaloup_low_radps (" + Str(low) +
         ") [rad/s], got " + Str(high));
  }
  if (config.oustaloup_order < 1 || config.oustaloup_order > kMaxOustaloupOrder) {
    Fail("oustaloup_order must be in [1, " + Str(kMaxOustaloupOrder) + "], got " +
         Str(config.oustaloup_order));
  }
}

}  // namespace

std::unique_ptr<FractionalOperator> MakeFractionalOperator(const FractionalConfig& config,
                                                           const double order, const double dt_s) {
  if (!std::isfinite(order) || order <= -1.0 || order >= 1.0 || order == 0.0) {
    Fail("fractional order must be in (-1, 0) or (0, 1), got " + Str(order));
  }
  if (!std::isfinite(dt_s) || dt_s <= 0.0) {
    Fail("dt_s must be finite and > 0 [s], got " + Str(dt_s));
  }
  if (config.form != FractionalForm::kCaputo && config.form != FractionalForm::kRiemannLiouville) {
    Fail("unknown form " + Str(static_cast<int>(config.form)));
  }
  std::unique_ptr<FractionalOperator> op;
  switch (config.method) {
    case FractionalMethod::kGrunwaldLetnikov:
      op = std::make_unique<ShortMemoryGrunwaldLetnikov>(order, dt_s,
                                                         GrunwaldLetnikovSamples(config, dt_s));
      break;
    case FractionalMethod::kOustaloup:
      CheckOustaloup(config);
      op = std::make_unique<OustaloupFilter>(order, dt_s, config.oustaloup_low_radps,
                                             config.oustaloup_high_radps, config.oustaloup_order);
      break;
    default:
      Fail("unknown method " + Str(static_cast<int>(config.method)));
  }
  // For order < 0 (the integral D^−β) the Caputo and Riemann–Liouville forms coincide: there is
  // no initial-value term, so the form is ignored.
  if (config.form == FractionalForm::kCaputo && order > 0.0) {
    return std::make_unique<CaputoForm>(std::move(op));
  }
  return op;
}

}  // namespace adcs::control
