#include "pdeode/analysis/robustness.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <future>
#include <thread>

namespace pdeode::analysis {

namespace {

/// f(δ) = abscissa(δ) + threshold: stable exactly where f < 0.
struct Probe {
  const std::function<double(double)>& abscissa;
  double threshold;
  std::atomic<int>& evaluations;
  double operator()(double delta) const {
    ++evaluations;
    return abscissa(delta) + threshold;
  }
};

bool Stable(double f) { return f < 0.0; }  // NaN (no spectrum) is not stability

/// Narrows [good, bad] (f(good) < 0 ≤ f(bad), or f(bad) not finite) to width `tolerance`.
/// Regula falsi on f with the Illinois weighting (the end kept twice has its f halved), each
/// trial kept tolerance/2 inside the bracket so that a trial next to the crossing closes it from
/// the other side; bisection when f(bad) is not finite or three trials did not halve the bracket.
/// The abscissa is continuous in δ and piecewise smooth (a maximum of eigenvalues' real parts),
/// so this needs 3 to 5 spectra where bisection from 0.1 to 1e-3 needs 7 to 10.
double Narrow(const Probe& f, double sign, double good, double f_good, double bad, double f_bad, double tolerance) {
  int last_moved = 0;  // +1: the last trial replaced good, −1: bad
  int since_halved = 0;
  double width_before = bad - good;
  while (bad - good > tolerance) {
    const bool secant = std::isfinite(f_bad) && std::isfinite(f_good) && since_halved < 3;
    double trial = secant ? good + (bad - good) * (-f_good) / (f_bad - f_good) : 0.5 * (good + bad);
    trial = std::clamp(trial, good + 0.5 * tolerance, bad - 0.5 * tolerance);
    const double value = f(sign * trial);
    if (Stable(value)) {
      if (last_moved == +1) f_bad *= 0.5;
      good = trial;
      f_good = value;
      last_moved = +1;
    } else {
      if (last_moved == -1) f_good *= 0.5;
      bad = trial;
      f_bad = value;
      last_moved = -1;
    }
    if (!secant || bad - good <= 0.5 * width_before) {
      width_before = bad - good;
      since_halved = 0;
    } else {
      ++since_halved;
    }
  }
  return good;
}

/// One side: the last stable |δ| and whether the bound was reached stably. Doubling from 0.1
/// (every trial, so a loop unstable at 0.4 but stable at 10 is caught), then Narrow.
std::pair<double, bool> SearchSide(const Probe& f, double f_nominal, double sign, double bound, double tolerance) {
  double good = 0.0;
  double f_good = f_nominal;
  double step = std::min(0.1, bound);
  while (true) {
    const double trial = std::min(step, bound);
    const double value = f(sign * trial);
    if (!Stable(value)) return {Narrow(f, sign, good, f_good, trial, value, tolerance), false};
    good = trial;
    f_good = value;
    if (trial >= bound) return {good, true};
    step *= 2;
  }
}

}  // namespace

MarginResult SearchMargin(const std::function<double(double)>& abscissa, const MarginOptions& options) {
  MarginResult result;
  std::atomic<int> evaluations{0};
  const Probe f{abscissa, options.threshold, evaluations};
  const double f_nominal = f(0.0);
  result.nominal_stable = Stable(f_nominal);
  if (result.nominal_stable) {
    const double lower = std::min(options.max, 1.0 - 1e-3);
    const auto minus_side = [&] { return SearchSide(f, f_nominal, -1.0, lower, options.tolerance); };
    if (options.concurrent && std::thread::hardware_concurrency() > 1) {
      // The two sides are independent: the side below 0 on a second thread.
      auto minus = std::async(std::launch::async, minus_side);
      std::tie(result.plus, result.plus_capped) = SearchSide(f, f_nominal, +1.0, options.max, options.tolerance);
      std::tie(result.minus, result.minus_capped) = minus.get();
    } else {
      std::tie(result.plus, result.plus_capped) = SearchSide(f, f_nominal, +1.0, options.max, options.tolerance);
      std::tie(result.minus, result.minus_capped) = minus_side();
    }
  }
  result.evaluations = evaluations.load();
  return result;
}

}  // namespace pdeode::analysis
