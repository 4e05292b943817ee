#pragma once
/// @file
/// Damped wave (string) as a pdeode PDE model.
///
/// PDE        z_tt = c² z_xx + β z_xxt − d z_t  on (0, ℓ),  c > 0, viscous damping d, physical
///            Kelvin–Voigt damping β ≥ 0 (`kelvin_voigt`, default 0). d < 0 (negative damping:
///            the aerodynamic pumping of a galloping cable) needs β > 0: a mode cos/sin(κx) has
///            λ² + (d + βκ²) λ + c²κ² = 0, so β = 0 would make every mode grow (Re λ = −d/2),
///            while with β > 0 only the finitely many κ with d + βκ² < 0 are unstable.
/// BC at 0    (the ODE end) `free`   z_x(0) = 0
///                          `fixed`  z(0) = 0
///                          `damped` z_x(0) = k z_t(0), k > 0 (c k = 1 is the absorbing end:
///                                   with c = 1, k = 1 it is the sensor of the paper's Example 5.2)
/// BC at ℓ    the input: `dirichlet` z(ℓ) = u  or  `neumann` z_x(ℓ) = u; with β > 0 the Neumann
///            input is the force c² z_x(ℓ) + β z_xt(ℓ) = c² u.
/// Output     `displacement` z(0), `velocity` z_t(0), or `slope` z_x(0) (the force at the ODE end;
///            the only nonzero output of a fixed end). D = 0.
/// Unsupported (InputError): fixed end with displacement/velocity output and free end with slope
///            output (the output is identically zero); free end with Neumann input (rigid-body
///            eigenvalue λ = 0, a Jordan block when d = 0); β > 0 with a damped end (no closed
///            form) or a Dirichlet input (its u̇ would enter the Kelvin–Voigt stencil), so β > 0
///            means fixed end, Neumann input, slope output; d < 0 with β = 0; an unstable mode
///            with a double root, (d + βκ²)² = 4c²κ² (a Jordan block).
///
/// Transfer function: (s² + d s) ẑ = (c² + β s) ẑ_xx, i.e. ẑ_xx = q ẑ with
///   q = μ² = (s² + d s)/(c² + β s). Let
///   Ch(x) = cosh(μx), Sh(x) = sinh(μx)/μ (entire in q, so no branch of √ is ever chosen) and
///   φ the solution of the condition at x = 0: free φ = Ch, fixed φ = Sh, damped φ = Ch + k s Sh.
///   Then ẑ = û φ/φ(ℓ) (Dirichlet) or û φ/φ'(ℓ) (Neumann), with Ch' = q Sh, Sh' = Ch, and
///     G(s) = N(s)/D(s),  N = φ(0) | s φ(0) | φ'(0),   D = φ(ℓ) | φ'(ℓ),
///   times c²/(c² + β s) for the Neumann input (the force condition gives
///   ẑ_x(ℓ) = c² û/(c² + β s)). Galloping cable (fixed, Neumann, slope):
///   G = c²/((c² + β s) cosh(μℓ)).
///   Example 5.2 (c = 1, d = 0, damped k = 1, Dirichlet, z(0)): G = 1/(cosh s + sinh s) = e^{−s}.
///   Krstic's string (free, Dirichlet, z(0), d = 0): G = 1/cosh(sℓ/c).
/// Eigenvalues (zeros of D):
///   free/fixed ends: s² + (d + βκ²) s + c² κ² = 0, λ = (−b ± √(b² − 4c²κ²))/2, b = d + βκ²,
///     with κ = (n + ½)π/ℓ (free–Dirichlet, fixed–Neumann), κ = nπ/ℓ, n ≥ 1 (fixed–Dirichlet).
///     β > 0: for large κ one root tends to −βκ², the other to −c²/β, where the eigenvalues
///     accumulate; KnownEigenvalues lists only those right of −c²/β (past an accumulation point
///     the order by decreasing real part has no next element).
///   damped end, d = 0, w = λℓ/c: Dirichlet e^{2w} = (ck − 1)/(ck + 1), Neumann λ = 0 or
///     e^{2w} = (1 − ck)/(1 + ck); so Re λ = (c/2ℓ) ln|(1 − ck)/(1 + ck)| for all nonzero λ, and
///     for ck = 1 there are none (the semigroup is nilpotent: Example 5.2).
///   damped end, d > 0: no closed form; Newton on D(s) from the eigenvalues of a fine A_h.
/// Info().stable_part_abscissa: free/fixed ends: the exact spectral abscissa; with β > 0 that of
///   the modes not reported unstable, at least −c²/β (the accumulation point). Damped end:
///   max(spectral abscissa, −c/(2ℓ)) — a valid bound, capped because near ck = 1 the continuous
///   decay is arbitrarily fast (ck = 1, d = 0: σ(A) = ∅, reported as −c/(2ℓ)), which no grid
///   reproduces (the grid modes of A_h decay at ≈ −c/ℓ for the default ν), and −∞ would break
///   the design contour.
/// Stability: free/fixed ends with d = β = 0 have σ(A) on the imaginary axis: NOT exponentially
///   stable (Info().stable_part_abscissa = 0; a Sylvester design needs the damping of a design,
///   e.g. Krstic's z_x(0) = k z_t(0)). Damped end + Neumann input: the rigid mode λ = 0 is
///   reported by UnstableModes() (φ = (1, 0)); the rest is stable. β > 0: every mode with
///   d + βκ² ≤ 0 is reported, a complex pair as one entry (λ with Im λ > 0), two real roots as
///   two entries, with φ = (sin κx, λ sin κx)/κ so that C φ = z_x(0) = 1 and ⟨B, ψ⟩ = the
///   residue of G at λ, c²N(λ)/((c² + βλ) D'(λ)).
/// State space H¹ × L² (displacement, velocity), energy norm ∫ c² z_x² + z_t² (+ (c²/ℓ) z(0)² for
///   damped–Neumann, where constants have no energy). Dirichlet input is NOT admissible on this
///   space (Info().input_admissible = false; the paper lifts it, Example 5.2); Neumann input is.
///
/// Discretization: nodes x_j = j h, h = ℓ/N. Energy-consistent (summation-by-parts) second-order
///   finite differences: mass m_j = h (h/2 at a boundary node that is a state), stiffness
///   c² Σ (z_{j+1} − z_j)²/h, i.e. the central z_xx inside and the ghost-node closures
///   v̇_0 = 2c²(z_1 − z_0)/h² − (2c²k/h) v_0 (damped; k = 0: free) and
///   v̇_N = 2c²(z_{N−1} − z_N)/h² + (2c²/h) u (Neumann). A Dirichlet input enters the stencil of
///   node N−1; a fixed end sets z_0 = 0.
///   Grid-mode damping (docs/backstepping.md §7): the central scheme keeps grid-scale modes with group
///   velocity → 0 that never reach the damped boundary (Re λ ≈ −1e-6 for Example 5.2). We add a
///   Kelvin–Voigt term β_num z_xxt with β_num = ν c h²/ℓ, assembled as the dissipative graph
///   Laplacian −(β_num/h) Σ (v_{j+1} − v_j)² over the edges whose two velocities are known (a
///   Dirichlet node's velocity u̇ is not available, so that edge is left out). It changes smooth
///   modes by O(h²) and damps grid modes (θ = κh ≈ π) at the O(1) rate ≈ (2νc/ℓ) sin²(θ/2).
///   ν = 0 gives the plain central scheme. The physical β adds to it: the same graph Laplacian
///   with β_total = β + β_num (ν = 0 keeps the physical damping). Over the edge (N−1, N), with
///   the mass h/2 of node N and the term (2c²/h) u, it is the force condition
///   c² z_x(ℓ) + β z_xt(ℓ) = c² u (the reason β > 0 needs the Neumann input).
/// States     [z_{j0..j1}, v_{j0..j1}] (block order), j0 = 1 for a fixed end else 0, j1 = N − 1 for
///            a Dirichlet input else N. A_h = [[0, I], [−M⁻¹K, −d I − M⁻¹(β_total L + boundary)]]:
///            tridiagonal blocks, ≤ 4 nonzeros per row.
/// C_h        z_0 | v_0 | slope: fixed (4 z_1 − z_2)/(2h), damped k v_0.
/// Gram       blockdiag(K (+ (c²/ℓ) e_0e_0ᵀ for damped–Neumann), M): positive definite.
/// Profiles   "displacement", "velocity" on x_0..x_N; rows of non-state nodes are zero (a fixed
///            end is exactly 0; the Dirichlet node holds the input u and its velocity u̇, which the
///            state does not contain).
/// Observed order of G_h(s) → G(s) at s ∈ {±i, 2i, 0.5+3i, 1, −0.5+i}, N = 50..400: 2.0 for every
///   supported combination (declared 2), the galloping cable included, see
///   tests/plugins/damped_wave_test.cpp (its reference numbers come from
///   tests/plugins/galloping_cable_reference.py).

#include <string>
#include <vector>

#include "pdeode/pde/operator.h"
#include "pdeode/pde/parameters.h"

namespace pdeode::plugins::damped_wave {

enum class LeftBoundary { kFree, kFixed, kDamped };
enum class InputKind { kDirichlet, kNeumann };
enum class OutputKind { kDisplacement, kVelocity, kSlope };

/// The configuration of one damped string (what the schema's parameters mean).
struct DampedWaveConfig {
  double length{1.0};            ///< ℓ > 0
  double speed{1.0};             ///< c > 0
  double damping{0.0};           ///< d in −d z_t (d < 0 only with kelvin_voigt > 0)
  LeftBoundary left_boundary{LeftBoundary::kDamped};
  double boundary_damping{1.0};  ///< k > 0 in z_x(0) = k z_t(0) (damped end only)
  InputKind input{InputKind::kDirichlet};
  OutputKind output{OutputKind::kDisplacement};
  double numerical_viscosity{0.5};  ///< ν ≥ 0: numerical β_num = ν c h²/ℓ (discretization only)
  double kelvin_voigt{0.0};  ///< physical β ≥ 0 in β z_xxt (fixed end, Neumann input only)
};

/// The published schema.
const ParameterSchema& DampedWaveSchema();

/// Reads a validated parameter set (made with DampedWaveSchema()).
DampedWaveConfig ConfigFromParameters(const ParameterSet& parameters);

class DampedWaveModel final : public PdeModel {
 public:
  /// @throws InputError for an out-of-range value or an unsupported combination.
  explicit DampedWaveModel(const DampedWaveConfig& config);

  ModelInfo Info() const override;
  Eigen::MatrixXcd TransferFunction(Complex s) const override;
  std::vector<Complex> KnownEigenvalues(int count) const override;
  std::vector<UnstableMode> UnstableModes() const override;
  DiscreteSystem Discretize(int resolution) const override;

  const DampedWaveConfig& config() const { return config_; }

  /// The characteristic function D(s) (zeros = σ(A)) and its derivative, for tests.
  Complex Characteristic(Complex s) const;

 private:
  /// G = factor · numerator/denominator; factor = c²/(c² + β s) for a Neumann input, else 1.
  struct Evaluation {
    Complex numerator, denominator, d_denominator;  ///< d_denominator: dD/ds (Newton, residues)
    Complex factor{1.0};
  };
  Evaluation Evaluate(Complex s) const;
  /// Free/fixed ends: the mode cos/sin(κ_n x) and its quadratic λ² + b λ + p = 0.
  struct ModalQuadratic {
    double kappa;         ///< κ_n
    double damping;       ///< b = d + β κ²
    double stiffness;     ///< p = c² κ²
    double discriminant;  ///< b² − 4p
    Complex upper, lower;  ///< the roots: larger real part first, or Im ≥ 0 first for a pair
  };
  ModalQuadratic Mode(int n) const;
  /// The modes n < this count hold every eigenvalue right of −c²/β and the rightmost stable one.
  int KelvinVoigtModeCount() const;
  double KelvinVoigtModeCountEstimate() const;  ///< the same, before the constructor has bounded it
  /// The leading modes with b ≤ 0 (Re λ ≥ 0); 0 for β = 0 (then d ≥ 0).
  int UnstableModeCount() const;
  std::vector<UnstableMode> KelvinVoigtUnstableModes() const;
  /// Eigenvalues for the damped end with d > 0: Newton on D from the eigenvalues of A_h.
  std::vector<Complex> NumericalEigenvalues(int count) const;
  double StablePartAbscissa() const;
  double SpectralAbscissaOfDampedEnd(double c, double d, double l, double ck) const;

  DampedWaveConfig config_;
  double stable_part_abscissa_{0.0};  ///< computed once: it may need an eigenvalue search
};

}  // namespace pdeode::plugins::damped_wave
