#include "pdeode/analysis/robustness.h"

#include <algorithm>
#include <cmath>

namespace pdeode::analysis {

namespace {

/// One side: the last stable |δ| (bisected) and whether the bound was reached stably.
std::pair<double, bool> SearchSide(const std::function<bool(double)>& stable, double sign, double bound,
                                   double tolerance) {
  double good = 0.0;
  double step = std::min(0.1, bound);
  while (true) {
    const double trial = std::min(step, bound);
    if (!stable(sign * trial)) {
      double bad = trial;
      while (bad - good > tolerance) {
        const double mid = 0.5 * (good + bad);
        (stable(sign * mid) ? good : bad) = mid;
      }
      return {good, false};
    }
    good = trial;
    if (trial >= bound) return {good, true};
    step *= 2;
  }
}

}  // namespace

MarginResult SearchMargin(const std::function<double(double)>& abscissa, const MarginOptions& options) {
  MarginResult result;
  const auto stable = [&](double delta) {
    ++result.evaluations;
    return abscissa(delta) < -options.threshold;
  };
  result.nominal_stable = stable(0.0);
  if (!result.nominal_stable) return result;
  std::tie(result.plus, result.plus_capped) = SearchSide(stable, +1.0, options.max, options.tolerance);
  const double lower = std::min(options.max, 1.0 - 1e-3);
  std::tie(result.minus, result.minus_capped) = SearchSide(stable, -1.0, lower, options.tolerance);
  return result;
}

}  // namespace pdeode::analysis
