#pragma once
/// @file
/// Multi-start bounded Nelder–Mead (NLopt LN_NELDERMEAD) on a pool of threads. Start k's
/// initial point is drawn from a generator seeded by (seed, k) alone, each start runs on its
/// own NLopt object and its own objective instance, and the results are stored by start
/// index: the outcome does not depend on the number of threads or on their scheduling.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace adcs::tuning {

/// An objective to minimise: f(x) for x inside the bounds. It may keep state (a law, a
/// plant) but is used by one thread only. A non-finite value is replaced by kFailedCost.
using Objective = std::function<double(const std::vector<double>& x)>;
/// Makes one objective instance per worker thread.
using ObjectiveFactory = std::function<Objective()>;

/// What replaces a NaN or infinite objective value (and is reported for a failed start).
inline constexpr double kFailedCost = 1e12;

struct MultiStartOptions {
  int starts{32};             ///< random starts (the paper's protocol: 500)
  std::uint64_t seed{1};      ///< start points depend on (seed, start index) only
  int threads{0};             ///< worker threads; 0 = std::thread::hardware_concurrency()
  int max_evaluations{150};   ///< per start (NM in 3–5 dimensions stops at ~60–100)
  double xtol_rel{1e-3};      ///< NLopt relative tolerance on x
  double ftol_rel{1e-5};      ///< NLopt relative tolerance on f
  double initial_step_fraction{0.1};  ///< simplex size as a fraction of each band's width
};

/// One Nelder–Mead run.
struct StartResult {
  int index{0};
  std::vector<double> start;
  std::vector<double> optimum;
  double cost{kFailedCost};
  int evaluations{0};
  std::string status;  ///< NLopt's stop reason, e.g. "XTOL_REACHED", "MAXEVAL_REACHED"
};

/// Called from a non-worker thread about once a second and once at the end.
struct Progress {
  int done{0};
  int total{0};
  double best_cost{kFailedCost};
  double elapsed_s{0.0};
  double eta_s{0.0};
};
using ProgressCallback = std::function<void(const Progress&)>;

/// Start k's initial point: uniform in [lower, upper], from a generator seeded by (seed, k).
std::vector<double> StartPoint(std::uint64_t seed, int index, const std::vector<double>& lower,
                               const std::vector<double>& upper);

/// Runs options.starts Nelder–Mead searches within [lower, upper]. Results sorted by start
/// index. Throws std::invalid_argument on empty or inconsistent bounds or starts < 1; an
/// exception from an objective is rethrown after the pool stops.
std::vector<StartResult> RunMultiStart(const ObjectiveFactory& factory,
                                       const std::vector<double>& lower,
                                       const std::vector<double>& upper,
                                       const MultiStartOptions& options,
                                       const ProgressCallback& progress = {});

/// The best start: lowest cost, ties to the lowest index. Throws on an empty list.
const StartResult& Best(const std::vector<StartResult>& results);

}  // namespace adcs::tuning
