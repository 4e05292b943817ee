#include "pdeode/analysis/robustness.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <future>
#include <system_error>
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

/// Narrows [good, bad] (f(good) < 0 ≤ f(bad), or f(bad) not finite) to width `tolerance` by the
/// ITP method (Oliveira & Takahashi, ACM TOMS 47(1), 2020: interpolate, truncate, project): the
/// regula falsi point of f, moved toward the midpoint by κ₁ w², then projected into the ball
/// around the midpoint that keeps the evaluations within one of bisection's. The abscissa is
/// continuous in δ and piecewise smooth (a maximum of eigenvalues' real parts), and there the
/// interpolation converges superlinearly (compare_string.yaml: 5 spectra where bisection needs
/// 8), and never takes more than bisection's count plus one. Where f is not finite (no spectrum)
/// the step is the midpoint.
double Narrow(const Probe& f, double sign, double good, double f_good, double bad, double f_bad, double tolerance) {
  if (!(bad - good > tolerance)) return good;
  const double epsilon = 0.5 * tolerance;
  const double halvings = std::ceil(std::log2((bad - good) / (2.0 * epsilon)));
  const double most = halvings + 1.0;  // n₀ = 1 spare evaluation
  const double kappa1 = 0.2 / (bad - good);
  // The projection halves the bracket's bound exactly; its rounding (a few ulps of δ) is not a
  // reason for one more spectrum.
  const double width = tolerance * (1.0 + 1e-9);
  for (int j = 0; bad - good > width; ++j) {
    const double middle = 0.5 * (good + bad);
    const double radius = epsilon * std::exp2(most - j) - 0.5 * (bad - good);
    const double shrink = kappa1 * (bad - good) * (bad - good);
    double falsi = (f_bad * good - f_good * bad) / (f_bad - f_good);
    if (!std::isfinite(falsi)) falsi = middle;
    const double toward = middle >= falsi ? 1.0 : -1.0;
    const double truncated = shrink <= std::abs(middle - falsi) ? falsi + toward * shrink : middle;
    double trial = std::abs(truncated - middle) <= radius ? truncated : middle - toward * radius;
    if (!(trial > good && trial < bad)) trial = middle;
    if (!(trial > good && trial < bad)) break;  // the bracket is a few ulps wide
    const double value = f(sign * trial);
    if (Stable(value)) {
      good = trial;
      f_good = value;
    } else {
      bad = trial;
      f_bad = value;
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
  const double f_nominal = std::isnan(options.nominal_abscissa) ? f(0.0) : options.nominal_abscissa + options.threshold;
  result.nominal_stable = Stable(f_nominal);
  if (result.nominal_stable) {
    const double lower = std::min(options.max, 1.0 - 1e-3);
    const auto minus_side = [&] { return SearchSide(f, f_nominal, -1.0, lower, options.tolerance); };
    std::future<std::pair<double, bool>> minus;
    if (options.concurrent && std::thread::hardware_concurrency() > 1) {
      // The two sides are independent: the side below 0 on a second thread, if one starts.
      try {
        minus = std::async(std::launch::async, minus_side);
      } catch (const std::system_error&) {
      }
    }
    std::tie(result.plus, result.plus_capped) = SearchSide(f, f_nominal, +1.0, options.max, options.tolerance);
    std::tie(result.minus, result.minus_capped) = minus.valid() ? minus.get() : minus_side();
  }
  result.evaluations = evaluations.load();
  return result;
}

}  // namespace pdeode::analysis
