/// The fixed step of `rk4` (docs/integrators.md): from the spectral radius, then checked on the
/// discrete propagator itself, because ρ(A) does not bound the step of a non-normal A (upwind
/// transport: ρ = 1.5 c/Δx, but the symbol reaches 4 c/Δx).
#include <fmt/format.h>

#include <cmath>
#include <random>
#include <utility>

#include "pdeode/analysis/spectrum.h"
#include "pdeode/core/error.h"
#include "pdeode/simulation/integrator.h"

namespace pdeode::simulation {
namespace {

/// x ← R(hA)^steps x, R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 (one classical RK4 step each);
/// returns the largest ‖x‖ on the way.
double PropagateRk4(const Eigen::SparseMatrix<double>& a, double h, int steps, Eigen::VectorXd& x) {
  Eigen::VectorXd k1(x.size()), k2(x.size()), k3(x.size()), k4(x.size());
  double peak = x.norm();
  for (int i = 0; i < steps; ++i) {
    k1.noalias() = a * x;
    k2.noalias() = a * (x + 0.5 * h * k1);
    k3.noalias() = a * (x + 0.5 * h * k2);
    k4.noalias() = a * (x + h * k3);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    peak = std::max(peak, x.norm());
  }
  return peak;
}

/// The peak and the final norm of RK4 at step h from a fixed random start over `steps` steps.
std::pair<double, double> Probe(const Eigen::SparseMatrix<double>& a, double h, int steps) {
  std::mt19937 generator(20261216);
  std::normal_distribution<double> normal;
  Eigen::VectorXd x(a.rows());
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = normal(generator);
  x /= x.norm();
  const double peak = PropagateRk4(a, h, steps, x);
  const double end = x.norm();
  const double inf = std::numeric_limits<double>::infinity();
  return {std::isfinite(peak) ? peak : inf, std::isfinite(end) ? end : inf};
}

/// RK4 at h is numerically stable on A when, over the same time, it grows no more than at h/2 up
/// to a factor 2 (peak and end): the physical growth (unstable plant modes, non-normal transients)
/// is the same at both steps; a numerically unstable mode's |R(hλ)| > 1 compounds per step. The
/// peak matters on a finite transport line, where an unstable wave packet grows while it
/// crosses and then leaves.
bool ProbeSaysStable(const Eigen::SparseMatrix<double>& a, double h) {
  constexpr int kSteps = 128;
  const auto [coarse_peak, coarse_end] = Probe(a, h, kSteps);
  const auto [fine_peak, fine_end] = Probe(a, 0.5 * h, 2 * kSteps);
  return std::isfinite(coarse_peak) && coarse_peak <= 2.0 * fine_peak && coarse_end <= 2.0 * fine_end + 1e-12;
}

}  // namespace

double StableRk4Step(const Eigen::SparseMatrix<double>& a, double dt_output, double* spectral_radius,
                     int* probe_reductions) {
  double rho = std::numeric_limits<double>::quiet_NaN();
  try {
    rho = analysis::SpectralRadius(a);
  } catch (const Error&) {
    // A dense spectrum that did not converge: the caller falls back to the adaptive pair.
  }
  if (spectral_radius != nullptr) *spectral_radius = rho;
  if (probe_reductions != nullptr) *probe_reductions = 0;
  if (!std::isfinite(rho)) return 0.0;
  double stable = rho == 0.0 ? dt_output : 0.9 * kRk4StableRadius / rho;
  for (int reduction = 0; a.rows() > 0 && !ProbeSaysStable(a, std::min(stable, dt_output)); ++reduction) {
    if (reduction == 12) return 0.0;  // 0.7^12 ≈ 1/70 of the first step and still unstable
    stable *= 0.7;
    if (probe_reductions != nullptr) *probe_reductions = reduction + 1;
  }
  // Whole steps per output interval: the outputs are RK4 steps, not interpolants.
  const double per_output = std::ceil(dt_output / stable);
  return dt_output / per_output;
}

}  // namespace pdeode::simulation
