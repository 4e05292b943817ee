#include "plugins/heat_plate/plate_modes.h"

#include <boost/math/tools/toms748_solve.hpp>

#include <cmath>
#include <cstdint>
#include <string>

#include "pdeode/core/error.h"

namespace pdeode::plugins::heat_plate {

namespace {

constexpr double kPi = 3.14159265358979323846;
using Kind = EdgeCondition::Kind;

/// κ_k of the pair with Robin ends replaced by `robin_as` (Neumann: β = 0, Dirichlet: β = ∞).
double ClosedFormWavenumber(Kind low, Kind high, int k, double length, Kind robin_as) {
  if (low == Kind::kRobin) low = robin_as;
  if (high == Kind::kRobin) high = robin_as;
  const bool dirichlet_low = low == Kind::kDirichlet, dirichlet_high = high == Kind::kDirichlet;
  if (dirichlet_low && dirichlet_high) return (k + 1) * kPi / length;
  if (dirichlet_low || dirichlet_high) return (k + 0.5) * kPi / length;
  return k * kPi / length;
}

}  // namespace

ModeFamily::ModeFamily(double length, EdgeCondition low, EdgeCondition high)
    : length_(length), low_(low), high_(high) {}

const ModeFamily::Mode& ModeFamily::Get(int k) const {
  PDEODE_DEMAND(k >= 0);
  if (k >= count_.load(std::memory_order_acquire)) Grow(k);
  return chunks_[static_cast<std::size_t>(k / kChunk)][static_cast<std::size_t>(k % kChunk)];
}

void ModeFamily::Grow(int k) const {
  if (k >= kChunk * kChunks) {
    throw NumericalError("heat_plate: more than 2^20 tangential modes asked for (mode " + std::to_string(k) + ")");
  }
  const std::lock_guard<std::mutex> lock(growing_);
  for (int n = count_.load(std::memory_order_relaxed); n <= k; ++n) {
    auto& chunk = chunks_[static_cast<std::size_t>(n / kChunk)];
    if (!chunk) chunk = std::make_unique<Mode[]>(kChunk);
    chunk[static_cast<std::size_t>(n % kChunk)] = Compute(n);
    count_.store(n + 1, std::memory_order_release);
  }
}

double ModeFamily::Wavenumber(int k) const { return Get(k).kappa; }

ModeFamily::Mode ModeFamily::Compute(int k) const {
  const double l = length_;
  const double b0 = low_.beta, bl = high_.beta;
  double kappa = 0.0;
  if (low_.kind != Kind::kRobin && high_.kind != Kind::kRobin) {
    kappa = ClosedFormWavenumber(low_.kind, high_.kind, k, l, Kind::kNeumann);
  } else {
    // The right-end condition applied to the function that satisfies the left one; for the
    // Robin left end T = cos κτ + β0 sin(κτ)/κ, which stays finite at κ = 0.
    const auto end_condition = [&](double kappa_) {
      const double c = std::cos(kappa_ * l), sn = std::sin(kappa_ * l);
      const double sinc = kappa_ == 0.0 ? l : sn / kappa_;
      double value = 0.0, slope = 0.0;  // T(L), T'(L)
      switch (low_.kind) {
        case Kind::kNeumann: value = c; slope = -kappa_ * sn; break;
        case Kind::kDirichlet: value = sinc; slope = c; break;
        case Kind::kRobin: value = c + b0 * sinc; slope = -kappa_ * sn + b0 * c; break;
      }
      switch (high_.kind) {
        case Kind::kNeumann: return slope;
        case Kind::kDirichlet: return value;
        case Kind::kRobin: return slope + bl * value;
      }
      return value;
    };
    const double low = ClosedFormWavenumber(low_.kind, high_.kind, k, l, Kind::kNeumann);
    const double high = ClosedFormWavenumber(low_.kind, high_.kind, k, l, Kind::kDirichlet);
    const double f_low = end_condition(low), f_high = end_condition(high);
    PDEODE_THROW_UNLESS(f_low * f_high < 0.0,
                        "heat_plate: the Robin eigenvalue {} of an edge pair could not be bracketed "
                        "(Robin coefficients {:g}, {:g} too large or too small)", k, b0, bl);
    std::uintmax_t iterations = 200;
    const auto root = boost::math::tools::toms748_solve(end_condition, low, high, f_low, f_high,
                                                        boost::math::tools::eps_tolerance<double>(52), iterations);
    kappa = 0.5 * (root.first + root.second);
  }
  Mode mode;
  mode.kappa = kappa;
  switch (low_.kind) {
    case Kind::kNeumann: mode.p = 1.0; break;
    case Kind::kDirichlet: mode.q = 1.0; break;
    case Kind::kRobin: mode.p = 1.0; mode.q = b0 / kappa; break;  // κ > 0: no Robin zero mode
  }
  double norm2 = 0.0;
  if (kappa == 0.0) {
    norm2 = mode.p * mode.p * l;
  } else {
    // ∫cos², ∫sin², ∫sin·cos over (0, L).
    const double half = std::sin(2.0 * kappa * l) / (4.0 * kappa);
    const double sn = std::sin(kappa * l);
    norm2 = mode.p * mode.p * (l / 2 + half) + mode.q * mode.q * (l / 2 - half) +
            2.0 * mode.p * mode.q * sn * sn / (2.0 * kappa);
  }
  const double scale = 1.0 / std::sqrt(norm2);
  mode.p *= scale;
  mode.q *= scale;
  return mode;
}

double ModeFamily::Value(int k, double tau) const {
  const Mode& mode = Get(k);
  return mode.p * std::cos(mode.kappa * tau) + mode.q * std::sin(mode.kappa * tau);
}

double ModeFamily::Integral(int k, double from, double to) const {
  const Mode& mode = Get(k);
  if (mode.kappa == 0.0) return mode.p * (to - from);
  const double kap = mode.kappa;
  return (mode.p * (std::sin(kap * to) - std::sin(kap * from)) + mode.q * (std::cos(kap * from) - std::cos(kap * to))) /
         kap;
}

NormalProfile NormalProfile::At(Complex m, double xi, bool with_integral) {
  NormalProfile out;
  const Complex x = m * xi * xi;
  if (std::abs(x) < 1.0) {
    // cosh μξ = Σ x^j/(2j)!, sinh(μξ)/μ = ξ Σ x^j/(2j+1)!, (cosh μξ − 1)/m = ξ² Σ x^j/(2j+2)!.
    Complex c = 0.0, s = 0.0, q = 0.0, term = 1.0;  // term = x^j/(2j)!
    for (int j = 0; j < 24; ++j) {
      const double odd = 2.0 * j + 1.0, even = 2.0 * j + 2.0;
      c += term;
      s += term / odd;
      q += term / (odd * even);
      term *= x / (odd * even);
    }
    out.exponent = 0.0;
    out.c = c;
    out.s = xi * s;
    out.q = xi * xi * q;
    return out;
  }
  const Complex mu = std::sqrt(m);  // principal branch: Re μ ≥ 0
  const Complex e = std::exp(-2.0 * mu * xi);
  out.exponent = mu * xi;
  out.c = 0.5 * (1.0 + e);
  out.s = 0.5 * (1.0 - e) / mu;
  if (with_integral) out.q = (0.5 * (1.0 + e) - std::exp(-mu * xi)) / m;
  return out;
}

}  // namespace pdeode::plugins::heat_plate
