#pragma once
/// @file
/// Transport line (pure delay with reaction) as a pdeode PDE model.
///
/// PDE        z_t = c z_x + r z  on (0, ℓ),  c > 0, r real.
///            The signal travels toward x = 0, where the ODE sits: z(x, t) = e^{rτ} u(t − τ)
///            with τ = (ℓ − x)/c once the initial state has left the line.
/// BCs        inflow z(ℓ, t) = u(t) (the input); no condition at the outflow x = 0.
/// I/O        one input "z(ℓ)", one output y = z(0) ("z(0)"); D = 0.
/// Transfer   ẑ_x = ((s − r)/c) ẑ, ẑ(ℓ) = û  ⇒  G(s) = e^{−(s − r)ℓ/c},
///            entire: A has empty spectrum (no eigenvalues at all).
/// Semigroup  (T(t)z)(x) = e^{rt} z(x + ct) for x + ct < ℓ, else 0: nilpotent (T(t) = 0 for
///            t ≥ ℓ/c), so exponentially stable for every r; ‖T(t)‖ ≤ e^{rt} for t < ℓ/c.
///            Info().stable_part_abscissa: every real number bounds the empty spectrum; we
///            report the conventional finite margin −c/ℓ (−∞ would break the design contour).
/// Discretization (method of lines, nodes x_j = j h, h = ℓ/N, j = 0..N; z_N = u is the input):
///   scheme "upwind2" (default): second-order upwind; upwind is the x + h side because
///     information moves toward x = 0:
///       z_x(x_j) ≈ (−3 z_j + 4 z_{j+1} − z_{j+2}) / (2h),   j = 0..N−2,
///     and the second-order central stencil (z_N − z_{N−2})/(2h) at the last node j = N−1.
///   scheme "upwind1": first-order upwind z_x ≈ (z_{j+1} − z_j)/h (monotone, order 1 as a method
///     of lines, too inaccurate under BDF or RK4, see docs/backstepping.md §7). Its explicit Euler
///     step at h/c is the exact shift, which the host's `characteristic` integrator uses: exact
///     at the nodes for any inflow (docs/integrators.md).
/// States     z_0 .. z_{N−1} (N states); the inflow node is the input, not a state.
/// Jacobian   A_h upper triangular except the single entry (N−1, N−2): block upper triangular
///            with diagonal r − 3c/(2h) (rows 0..N−3) and the trailing 2×2 block
///            [[r − 3a, 4a], [−a, r]], a = c/(2h), whose eigenvalues are r + a(−3 ± i√7)/2.
///            So σ(A_h) lies in Re ≤ r − 3c/(4h) → −∞ (upwind1: σ = {r − c/h}). A_h is highly
///            non-normal (a Jordan-like block), so numerically computed eigenvalues spread
///            over the ε-pseudospectrum, which the symbol −a(e^{iθ} − 1)(e^{iθ} − 3) + r keeps in
///            Re ≤ r.
/// B_h        rows N−2 (−c/(2h)) and N−1 (c/(2h)); C_h = e_0ᵀ (y = z_0), D_h = 0.
/// Gram       trapezoid L² weights: h/2 at x_0, h at x_1..x_{N−1} (the weight of x_N belongs to
///            the input, which is not part of the state).
/// Profile    "z" on x_0..x_N; the row of the inflow node x_N is zero because z_N = u is the
///            input, not a state (the host adds u there if it wants the full profile).
/// Observed order of G_h(s) → G(s) (s ∈ {±i, 2i, 0.5+3i, 1, −0.5+i}, N = 50..400, ℓ = c = 1):
///   upwind2: 2.0 (declared 2); upwind1: 1.0 (declared 1). See tests/plugins/transport_test.cpp.

#include <string>

#include "pdeode/pde/operator.h"
#include "pdeode/pde/parameters.h"

namespace pdeode::plugins::transport {

enum class Scheme { kUpwind2, kUpwind1 };

/// The configuration of one transport line (what the schema's parameters mean).
struct TransportConfig {
  double length{1.0};    ///< ℓ > 0
  double speed{1.0};     ///< c > 0, toward x = 0
  double reaction{0.0};  ///< r, any real
  Scheme scheme{Scheme::kUpwind2};
};

/// The published schema: length, speed, reaction, scheme.
const ParameterSchema& TransportSchema();

/// Reads a validated parameter set (made with TransportSchema()).
TransportConfig ConfigFromParameters(const ParameterSet& parameters);

class TransportModel final : public PdeModel {
 public:
  /// @throws InputError for a length or speed that is not > 0 or a non-finite reaction.
  explicit TransportModel(const TransportConfig& config);

  ModelInfo Info() const override;
  Eigen::MatrixXcd TransferFunction(Complex s) const override;
  /// Empty: the point spectrum of A is empty (not "unknown").
  std::vector<Complex> KnownEigenvalues(int count) const override;
  /// Empty: there are no eigenvalues, hence none with Re ≥ 0.
  std::vector<UnstableMode> UnstableModes() const override;
  DiscreteSystem Discretize(int resolution) const override;

  const TransportConfig& config() const { return config_; }

 private:
  TransportConfig config_;
};

}  // namespace pdeode::plugins::transport
