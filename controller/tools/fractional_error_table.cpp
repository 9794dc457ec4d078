// fractional_error_table: prints (as Markdown) the error of the bounded fractional operators
// against closed forms over 0..t_end, their steady-state frequency response, and what each does
// to the Caputo initial-value term. The numbers in controller/FRACTIONAL.md come from it.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "adcs/common/cli_parse.h"
#include "adcs/control/fractional/fractional_operator.h"
#include "adcs/control/fractional/grunwald_letnikov_weights.h"
#include "adcs/control/fractional/oustaloup_design.h"

namespace {

using adcs::control::FractionalConfig;
using adcs::control::FractionalForm;
using adcs::control::FractionalMethod;

struct Method {
  std::string label;
  FractionalConfig config;
  bool prewarp{false};  // frequency table only
};

// A band edge as the docs write it: 300, 0.1, 1e3, 1e-5.
std::string Edge(double radps) {
  const double e = std::round(std::log10(radps));
  char text[32];
  if (std::abs(e) > 2 && std::abs(radps - std::pow(10.0, e)) < 1e-12 * radps) {
    std::snprintf(text, sizeof text, "1e%d", static_cast<int>(e));
  } else {
    std::snprintf(text, sizeof text, "%g", radps);
  }
  return text;
}

std::string Describe(const FractionalConfig& c, bool prewarp = false) {
  char text[96];
  if (c.method == FractionalMethod::kGrunwaldLetnikov) {
    std::snprintf(text, sizeof text, "GL, L dt = %g s", c.memory_s);
  } else {
    std::snprintf(text, sizeof text, "Oustaloup N=%d [%s, %s]%s", c.oustaloup_order,
                  Edge(c.oustaloup_low_radps).c_str(), Edge(c.oustaloup_high_radps).c_str(),
                  prewarp ? " prewarped" : "");
  }
  return text;
}

// One closed-form check: which axis of which run, and the exact value.
struct Check {
  std::string name;
  double order_sign;  // +1: D^β, −1: D^−β
  int axis;
  std::function<double(double t, double b)> exact;
};

const std::vector<Check>& Checks() {
  static const std::vector<Check> checks{
      {"D^β t", +1, 0, [](double t, double b) { return std::pow(t, 1 - b) / std::tgamma(2 - b); }},
      {"RL D^β 1", +1, 1, [](double t, double b) { return std::pow(t, -b) / std::tgamma(1 - b); }},
      {"D^−β 1", -1, 0, [](double t, double b) { return std::pow(t, b) / std::tgamma(1 + b); }},
      {"D^−β t", -1, 1, [](double t, double b) { return std::pow(t, 1 + b) / std::tgamma(2 + b); }},
  };
  return checks;
}

// Runs the operator over 0..t_end on (t, 1, e^−t) and records each axis at every sample.
std::vector<Eigen::Vector3d> Run(const FractionalConfig& c, double order, double dt, double t_end) {
  auto op = adcs::control::MakeFractionalOperator(c, order, dt);
  const auto n = static_cast<long>(std::llround(t_end / dt));
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(n + 1));
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt;
    const Eigen::Vector3d f{order > 0 ? t : 1.0, order > 0 ? 1.0 : t, std::exp(-t)};
    out.push_back(op->Step(f));
  }
  return out;
}

void PrintClosedForms(const std::vector<Method>& methods, const std::vector<double>& orders,
                      double dt, double t_end) {
  for (const double b : orders) {
    for (const Method& m : methods) {
      const auto deriv = Run(m.config, b, dt, t_end);
      const auto integ = Run(m.config, -b, dt, t_end);
      for (const Check& check : Checks()) {
        const auto& y = check.order_sign > 0 ? deriv : integ;
        double max_abs = 0, max_rel = 0;
        std::string at;
        for (std::size_t k = 0; k < y.size(); ++k) {
          const double t = static_cast<double>(k) * dt;
          if (t < 1.0 - 1e-9) continue;
          const double e = y[k][check.axis] - check.exact(t, b);
          const double rel = std::abs(e / check.exact(t, b));
          max_abs = std::max(max_abs, std::abs(e));
          max_rel = std::max(max_rel, rel);
          for (const double tp : {1.0, 10.0, 100.0, 200.0}) {
            if (std::abs(t - tp) < 0.5 * dt && tp <= t_end) {
              char cell[32];
              std::snprintf(cell, sizeof cell, " %.2e |", rel);
              at += cell;
            }
          }
        }
        for (const double tp : {1.0, 10.0, 100.0, 200.0}) {
          if (tp > t_end) at += " - |";
        }
        std::printf("| %s | %s | %g | %g |%s %.2e | %.2e |\n", m.label.c_str(), check.name.c_str(),
                    b, dt * 1e3, at.c_str(), max_abs, max_rel);
      }
    }
  }
}

// Steady-state response H(e^{jωdt}) of each bounded form, from its coefficients.
std::complex<double> Response(const Method& m, double order, double dt, double w) {
  const FractionalConfig& c = m.config;
  const std::complex<double> q = std::exp(std::complex<double>(0, -w * dt));  // z^−1
  if (c.method == FractionalMethod::kGrunwaldLetnikov) {
    const auto weights = adcs::control::GrunwaldLetnikovWeights(
        order, static_cast<std::size_t>(std::max(1.0, std::round(c.memory_s / dt))) + 1);
    std::complex<double> h = 0, qk = 1;
    for (const double wk : weights) {
      h += wk * qk;
      qk *= q;
    }
    return std::pow(dt, -order) * h;
  }
  const auto d = adcs::control::DesignOustaloup(order, c.oustaloup_low_radps,
                                                c.oustaloup_high_radps, c.oustaloup_order);
  std::complex<double> h = d.gain;
  for (std::size_t k = 0; k < d.zeros_radps.size(); ++k) {
    const auto s = adcs::control::TustinSection(d.zeros_radps[k], d.poles_radps[k], dt, m.prewarp);
    h *= (s.b0 + s.b1 * q) / (1.0 + s.a1 * q);
  }
  return h;
}

void PrintFrequency(const std::vector<Method>& methods, const std::vector<double>& orders,
                    double dt) {
  for (const double b : orders) {
    for (const double sign : {+1.0, -1.0}) {
      for (const Method& m : methods) {
        std::string cells;
        for (const double w : {1e-2, 1e-1, 1.0, 10.0, 100.0}) {
          const auto h = Response(m, sign * b, dt, w);
          const double gain_err = std::abs(h) / std::pow(w, sign * b) - 1.0;
          const double phase_err_deg =
              (std::arg(h) - sign * b * std::numbers::pi / 2) * 180 / std::numbers::pi;
          char cell[48];
          std::snprintf(cell, sizeof cell, " %+.1f%% %+.1f° |", 100 * gain_err, phase_err_deg);
          cells += cell;
        }
        std::printf("| %s | %g | %g |%s\n", m.label.c_str(), sign * b, dt * 1e3, cells.c_str());
      }
    }
  }
}

// Caputo D^β of e^−t: the exact tail is −t^−β/Γ(1−β) + O(t^−β−1); what do the bounded forms do?
void PrintCaputo(const std::vector<Method>& methods, const std::vector<double>& orders, double dt,
                 double t_end) {
  for (const double b : orders) {
    for (const Method& m : methods) {
      FractionalConfig c = m.config;
      c.form = FractionalForm::kCaputo;
      const auto y = Run(c, b, dt, t_end);
      const auto rl = Run(m.config, b, dt, t_end);
      std::string cells;
      for (const double t : {10.0, 100.0, 200.0}) {
        const auto k = static_cast<std::size_t>(std::llround(t / dt));
        char cell[64];
        std::snprintf(cell, sizeof cell, " %.4f (%.4f) / %.1e |", y[k][2],
                      -std::pow(t, -b) / std::tgamma(1 - b), rl[k][2]);
        cells += cell;
      }
      std::printf("| %s | %g | %g |%s\n", m.label.c_str(), b, dt * 1e3, cells.c_str());
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Prints the error tables of the bounded fractional operators (FRACTIONAL.md)."};
  double dt_s = 1e-3;
  double t_end_s = 200.0;
  std::vector<double> orders{0.1065, 0.2587, 0.5, 0.9};
  std::vector<double> windows_s{1.0, 10.0};
  int oustaloup_n = 5;
  double low_radps = 1e-3, high_radps = 1e3;
  bool prewarp = false;  // Tustin prewarping of each corner: analysis only, see FRACTIONAL.md
  std::string table = "all";
  app.add_option("--dt", dt_s, "sample period [s]")->check(CLI::PositiveNumber);
  app.add_option("--t-end", t_end_s, "run length [s]")->check(CLI::PositiveNumber);
  app.add_option("--orders", orders, "orders beta in (0, 1); each is run as D^b and D^-b");
  app.add_option("--windows", windows_s, "Grünwald–Letnikov memory_s values [s] (0: no GL row)");
  app.add_option("--oustaloup-n", oustaloup_n, "Oustaloup order N (0: none)");
  app.add_option("--low", low_radps, "Oustaloup band low edge [rad/s]");
  app.add_option("--high", high_radps, "Oustaloup band high edge [rad/s]");
  app.add_flag("--prewarp", prewarp,
               "frequency table only: prewarp each Oustaloup corner (not offered by the library)");
  app.add_option("--table", table, "closed|frequency|caputo|all")
      ->check(CLI::IsMember({"closed", "frequency", "caputo", "all"}));
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;

  std::vector<Method> methods;
  for (const double w : windows_s) {
    if (w == 0.0) continue;
    FractionalConfig c;
    c.memory_s = w;
    methods.push_back({Describe(c), c});
  }
  if (oustaloup_n > 0) {
    const FractionalConfig c{FractionalMethod::kOustaloup,
                             FractionalForm::kRiemannLiouville,
                             10.0,
                             low_radps,
                             high_radps,
                             oustaloup_n};
    methods.push_back({Describe(c, prewarp), c, prewarp});
  }
  if (table == "closed" || table == "all") {
    std::printf(
        "| method | check | β | dt [ms] | t=1 | t=10 | t=100 | t=200 | max abs | "
        "max rel |\n|---|---|---|---|---|---|---|---|---|---|\n");
    PrintClosedForms(methods, orders, dt_s, t_end_s);
  }
  if (table == "frequency" || table == "all") {
    std::printf(
        "\n| method | order | dt [ms] | ω = 0.01 | 0.1 | 1 | 10 | 100 rad/s |\n"
        "|---|---|---|---|---|---|---|---|\n");
    PrintFrequency(methods, orders, dt_s);
  }
  if (table == "caputo" || table == "all") {
    std::printf(
        "\n| method | β | dt [ms] | Caputo D^β e^−t (leading term) / RL, t = 10 s | t = 100 s | "
        "t = 200 s |\n|---|---|---|---|---|---|\n");
    PrintCaputo(methods, orders, dt_s, t_end_s);
  }
  return 0;
}
