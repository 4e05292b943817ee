// The explicit integrators (framework/src/simulation/erk_stepper.cpp) on systems with closed-form
// solutions: RK4's order, its stability radius, the step StableRk4Step chooses, and the adaptive
// ERK pair under its tolerance.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "pdeode/simulation/integrator.h"

namespace pdeode::simulation {
namespace {

using Sparse = Eigen::SparseMatrix<double>;

/// Block diagonal with rotation blocks [[−d, ω], [−ω, −d]], ω = ω_max (k + 1)/blocks: eigenvalues
/// −d ± iω on a line parallel to the imaginary axis, like a lightly damped wave's.
Sparse Rotations(int blocks, double omega_max, double damping) {
  std::vector<Eigen::Triplet<double>> entries;
  for (int k = 0; k < blocks; ++k) {
    const double omega = omega_max * (k + 1) / blocks;
    entries.emplace_back(2 * k, 2 * k, -damping);
    entries.emplace_back(2 * k + 1, 2 * k + 1, -damping);
    entries.emplace_back(2 * k, 2 * k + 1, omega);
    entries.emplace_back(2 * k + 1, 2 * k, -omega);
  }
  Sparse a(2 * blocks, 2 * blocks);
  a.setFromTriplets(entries.begin(), entries.end());
  return a;
}

Eigen::VectorXd Integrate(const Sparse& a, const Eigen::VectorXd& x0, double t_end, IntegratorOptions options) {
  LinearOdeIntegrator integrator(a, Sparse(a.rows(), 0), {}, x0, 0.0, options);
  integrator.AdvanceTo(t_end);
  return integrator.state();
}

IntegratorOptions Rk4(double step) {
  IntegratorOptions options;
  options.method = Method::kRk4;
  options.fixed_step = step;
  return options;
}

TEST(Rk4, ConvergesAtOrderFourOnTheHarmonicOscillator) {
  // x' = [[0, 1], [−1, 0]] x, x(0) = (1, 0): x(t) = (cos t, −sin t).
  const Sparse a = Rotations(1, 1.0, 0.0);
  const Eigen::Vector2d x0(1.0, 0.0);
  const double t_end = 10.0;
  const Eigen::Vector2d exact(std::cos(t_end), -std::sin(t_end));
  std::vector<double> errors;
  for (const double h : {0.1, 0.05, 0.025}) errors.push_back((Integrate(a, x0, t_end, Rk4(h)) - exact).norm());
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double order = std::log2(errors[i - 1] / errors[i]);
    // The global error of RK4 on this problem is t h⁴/120 + O(h⁶) per unit amplitude.
    EXPECT_NEAR(order, 4.0, 0.1) << "errors " << errors[i - 1] << " -> " << errors[i];
  }
  EXPECT_NEAR(errors[0], t_end * std::pow(0.1, 4) / 120.0, 0.2 * t_end * std::pow(0.1, 4) / 120.0);
}

TEST(Rk4, StableRadiusIsTheSmallestRadiusOfTheRegionInTheLeftHalfPlane) {
  // R(z) = 1 + z + z²/2 + z³/6 + z⁴/24, on rays z = r e^{iθ}, θ ∈ [π/2, 3π/2].
  const auto amplification = [](std::complex<double> z) {
    return std::abs(1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0);
  };
  double worst_inside = 0.0, worst_outside = 0.0;
  for (int k = 0; k <= 3600; ++k) {
    const double theta = M_PI / 2 + M_PI * k / 3600.0;
    const std::complex<double> ray = std::polar(1.0, theta);
    worst_inside = std::max(worst_inside, amplification(0.999 * kRk4StableRadius * ray));
    worst_outside = std::max(worst_outside, amplification(1.001 * kRk4StableRadius * ray));
  }
  EXPECT_LE(worst_inside, 1.0);
  EXPECT_GT(worst_outside, 1.0);
}

TEST(Rk4, StableStepKeepsAFastDampedSpectrumBoundedAndALargerOneDoesNot) {
  const double omega_max = 400.0;
  const Sparse a = Rotations(200, omega_max, 1.0);
  double rho = 0.0;
  const double dt_output = 0.02;
  const double h = StableRk4Step(a, dt_output, &rho);
  // ρ = |−1 + 400i|, by Arnoldi to its tolerance.
  EXPECT_NEAR(rho, std::abs(std::complex<double>(-1.0, omega_max)), 1e-2);
  EXPECT_LE(h * rho, 0.9 * kRk4StableRadius + 1e-12);
  // Rounded to divide the output interval: never below half the stable step.
  EXPECT_GE(h * rho, 0.45 * kRk4StableRadius);
  EXPECT_NEAR(dt_output / h, std::round(dt_output / h), 1e-9);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Ones(a.rows());
  // Inside the region every mode decays: |R(h λ)| ≤ 1 and the exact factor e^{−t} is below it.
  EXPECT_LE(Integrate(a, x0, 2.0, Rk4(h)).norm(), x0.norm());
  // 10 % beyond 2√2 on the (nearly) imaginary axis the fastest modes grow by |R| > 1 per step.
  EXPECT_GT(Integrate(a, x0, 2.0, Rk4(1.1 * 2.0 * std::sqrt(2.0) / omega_max)).norm(), 1e3 * x0.norm());
}

/// Second-order upwind transport z_t + z_x = 0 on N cells with zero inflow:
/// A = −(3I − 4S + S²)/(2Δx), S the shift. Triangular: every eigenvalue is −1.5/Δx, but the
/// symbol −(3 − 4e^{−iθ} + e^{−2iθ})/(2Δx) reaches −4/Δx at θ = π, and RK4 at Courant number
/// ν = h/Δx needs ν ≲ 0.70 (R(−4ν) ≤ 1).
Sparse UpwindTransport(int cells) {
  const double dx = 1.0 / cells;
  std::vector<Eigen::Triplet<double>> entries;
  for (int j = 0; j < cells; ++j) {
    entries.emplace_back(j, j, -3.0 / (2 * dx));
    if (j >= 1) entries.emplace_back(j, j - 1, 4.0 / (2 * dx));
    if (j >= 2) entries.emplace_back(j, j - 2, -1.0 / (2 * dx));
  }
  Sparse a(cells, cells);
  a.setFromTriplets(entries.begin(), entries.end());
  return a;
}

TEST(Rk4, ProbeCutsTheStepOfANonNormalTransportBelowItsSpectralRadiusBound) {
  const int cells = 100;
  const Sparse a = UpwindTransport(cells);
  const double dt_output = 0.1;
  const double h = StableRk4Step(a, dt_output);
  // ν = h / Δx inside RK4's bound for the symbol, and not needlessly small. (Arnoldi's ρ for
  // this defective matrix lands anywhere in its pseudospectrum; the probe decides.)
  EXPECT_LE(h * cells, 0.70);
  EXPECT_GE(h * cells, 0.2);
  // A smooth pulse halfway across the line: bounded at the chosen step.
  Eigen::VectorXd x0(cells);
  for (int j = 0; j < cells; ++j) x0(j) = std::sin(M_PI * (j + 0.5) / cells);
  EXPECT_LE(Integrate(a, x0, 0.5, Rk4(h)).norm(), x0.norm());
  // The step from the true spectral radius 1.5/Δx (ν = 0.9 · 2.6156 / 1.5 ≈ 1.57) amplifies the
  // grid's shortest waves by |R(−4ν)| ≈ 38 a step while they cross: what the probe catches.
  const double from_rho = 0.9 * kRk4StableRadius / (1.5 * cells);
  EXPECT_GT(Integrate(a, x0, 0.5, Rk4(from_rho)).norm(), 1e6 * x0.norm());
}

TEST(Rk4, StepOfAZeroMatrixIsTheOutputInterval) {
  EXPECT_EQ(StableRk4Step(Sparse(3, 3), 0.05), 0.05);
}

TEST(Erk, AdaptivePairMeetsItsTolerance) {
  const Sparse a = Rotations(3, 3.0, 0.1);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Ones(6);
  IntegratorOptions options;
  options.method = Method::kErk;
  options.rtol = 1e-9;
  options.atol = 1e-12;
  const double t_end = 5.0;
  const Eigen::VectorXd x = Integrate(a, x0, t_end, options);
  // Each block: e^{−0.1 t} times a rotation by ω t.
  Eigen::VectorXd exact(6);
  for (int k = 0; k < 3; ++k) {
    const double omega = k + 1.0, decay = std::exp(-0.1 * t_end);
    exact(2 * k) = decay * (std::cos(omega * t_end) + std::sin(omega * t_end));
    exact(2 * k + 1) = decay * (std::cos(omega * t_end) - std::sin(omega * t_end));
  }
  EXPECT_LT((x - exact).norm(), 1e-7);
}

}  // namespace
}  // namespace pdeode::simulation
