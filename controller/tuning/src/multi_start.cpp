#include "adcs/tuning/multi_start.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <nlopt.hpp>
#include <random>
#include <stdexcept>
#include <thread>

namespace adcs::tuning {
namespace {

std::string StatusName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "SUCCESS";
    case nlopt::STOPVAL_REACHED: return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED: return "FTOL_REACHED";
    case nlopt::XTOL_REACHED: return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED: return "MAXTIME_REACHED";
    default: return "FAILURE";
  }
}

struct ObjectiveData {
  Objective* objective{nullptr};
  std::vector<double> best_x;
  double best_f{kFailedCost};
  std::exception_ptr error;  // the objective's own exception (NLopt would replace it)
};

double Trampoline(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
  auto* d = static_cast<ObjectiveData*>(data);
  double f = kFailedCost;
  try {
    f = (*d->objective)(x);
  } catch (...) {
    d->error = std::current_exception();
    throw nlopt::forced_stop();
  }
  if (!std::isfinite(f)) f = kFailedCost;
  if (f < d->best_f) {
    d->best_f = f;
    d->best_x = x;
  }
  return f;
}

StartResult RunOne(Objective& objective, int index, const std::vector<double>& lower,
                   const std::vector<double>& upper, const MultiStartOptions& o) {
  const std::size_t n = lower.size();
  StartResult r;
  r.index = index;
  r.start = StartPoint(o.seed, index, lower, upper);
  nlopt::opt opt(nlopt::LN_NELDERMEAD, static_cast<unsigned>(n));
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  std::vector<double> step(n);
  for (std::size_t i = 0; i < n; ++i) step[i] = o.initial_step_fraction * (upper[i] - lower[i]);
  opt.set_initial_step(step);
  opt.set_maxeval(o.max_evaluations);
  opt.set_xtol_rel(o.xtol_rel);
  opt.set_ftol_rel(o.ftol_rel);
  ObjectiveData data{&objective, r.start, kFailedCost, nullptr};
  opt.set_min_objective(&Trampoline, &data);
  std::vector<double> x = r.start;
  double f = kFailedCost;
  try {
    r.status = StatusName(opt.optimize(x, f));
  } catch (const nlopt::roundoff_limited&) {
    r.status = "ROUNDOFF_LIMITED";  // the best point seen so far is still valid
  } catch (const nlopt::forced_stop&) {
    if (data.error) std::rethrow_exception(data.error);
    throw;
  }
  // The best point evaluated (NLopt's x on a normal stop; ours after a round-off stop).
  r.optimum = data.best_x;
  r.cost = data.best_f;
  r.evaluations = opt.get_numevals();
  return r;
}

}  // namespace

std::vector<double> StartPoint(std::uint64_t seed, int index, const std::vector<double>& lower,
                               const std::vector<double>& upper) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(index)};
  std::mt19937_64 gen(seq);
  std::vector<double> x(lower.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    // 53 random bits mapped to [0, 1): the same on every standard library.
    const double u = static_cast<double>(gen() >> 11) * 0x1.0p-53;
    x[i] = lower[i] + u * (upper[i] - lower[i]);
  }
  return x;
}

std::vector<StartResult> RunMultiStart(const ObjectiveFactory& factory,
                                       const std::vector<double>& lower,
                                       const std::vector<double>& upper,
                                       const MultiStartOptions& o,
                                       const ProgressCallback& progress) {
  if (lower.empty() || lower.size() != upper.size()) {
    throw std::invalid_argument("bounds must be non-empty and of equal size");
  }
  for (std::size_t i = 0; i < lower.size(); ++i) {
    if (!(lower[i] < upper[i])) throw std::invalid_argument("each lower bound must be < upper");
  }
  if (o.starts < 1) throw std::invalid_argument("starts must be at least 1");
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int threads =
      std::clamp(o.threads > 0 ? o.threads : static_cast<int>(hw), 1, o.starts);

  std::vector<StartResult> results(static_cast<std::size_t>(o.starts));
  std::atomic<int> next{0};
  std::mutex mutex;  // guards done, best, error (a non-RT tool: a lock is fine)
  std::condition_variable changed;
  int done = 0;
  double best = kFailedCost;
  std::exception_ptr error;

  const auto worker = [&] {
    try {
      Objective objective = factory();
      for (int k = next++; k < o.starts; k = next++) {
        StartResult r = RunOne(objective, k, lower, upper, o);
        const std::lock_guard lock(mutex);
        best = std::min(best, r.cost);
        results[static_cast<std::size_t>(k)] = std::move(r);
        ++done;
        changed.notify_all();
      }
    } catch (...) {
      const std::lock_guard lock(mutex);
      if (!error) error = std::current_exception();
      next = o.starts;  // the others stop after their current start
      changed.notify_all();
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  const auto report = [&](int d, double b) {
    if (!progress) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double eta = d > 0 ? elapsed / d * (o.starts - d) : 0.0;
    progress({d, o.starts, b, elapsed, eta});
  };
  {
    std::unique_lock lock(mutex);
    while (!changed.wait_for(lock, std::chrono::seconds(1),
                             [&] { return done == o.starts || error != nullptr; })) {
      const int d = done;
      const double b = best;
      lock.unlock();
      report(d, b);  // once a second, outside the lock
      lock.lock();
    }
  }
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  report(done, best);
  return results;
}

const StartResult& Best(const std::vector<StartResult>& results) {
  if (results.empty()) throw std::invalid_argument("no tuning results");
  // min_element keeps the first of equal elements: ties go to the lowest start index.
  return *std::min_element(results.begin(), results.end(),
                           [](const StartResult& a, const StartResult& b) {
                             return a.cost < b.cost;
                           });
}

}  // namespace adcs::tuning
