#pragma once
/// @file
/// The beam PDE plugin's model: a Kelvin–Voigt Euler–Bernoulli beam, clamped or pinned at 0, free
/// at ℓ and loaded there by a force or a moment — the shipped fourth-order operator (A_h grows
/// like h⁻⁴).
///
/// PDE      w_tt + d w_t + EI (w + β w_t)_xxxx = 0 on (0, ℓ) (unit mass per length), EI > 0,
///          1e-6 ≤ β ≤ 1, d of either sign (d < 0: a fluttering beam whose low modes grow).
/// Root     clamped: w = w_x = 0; pinned: w = 0, (w + β w_t)_xx = 0 at x = 0.
/// Tip      free at ℓ; with m = w + β w_t the load u enters as
///            force:  EI m_xx(ℓ) = 0, EI m_xxx(ℓ) = −u   (u > 0 pushes the tip toward w > 0),
///            moment: EI m_xx(ℓ) = u, EI m_xxx(ℓ) = 0.
/// Output   w(x₀) or w_t(x₀) at x₀ = ξ₀ ℓ, ξ₀ ∈ (0, 1] (`sensor_position`; 1: the tip).
///
/// Exact    In ξ = x/ℓ, W(ξ) = ŵ / û solves W'''' = κ⁴ W with κ⁴ = −(s² + d s) ℓ⁴ / p,
///          p = EI (1 + β s), the root conditions and W''(1) = ℓ² μ, W'''(1) = ℓ³ τ, (μ, τ) =
///          (0, −1/p) for the force and (1/p, 0) for the moment; G = W(ξ₀) (× s for the velocity).
///          A 4 × 4 boundary system, in a basis chosen for |κ|: for |κ| ≤ 3/2 the Krylov functions
///          K_j(ξ) = Σ_n κ⁴ⁿ ξ⁴ⁿ⁺ʲ/(4n + j)! (entire in κ⁴, so s → 0 and a rigid mode's pole are
///          exact), beyond it e^{r(ξ − ξ_r)} for the four roots r = ±κ, ±iκ, anchored at ξ_r = 1
///          where Re r > 0 and at 0 otherwise, so every entry is bounded by |κ|³ and nothing
///          overflows (checked to |s| = 1e6). Rows are scaled by |κ|^order.
/// Spectrum With the tip free, A's modes are the roots κ_j ℓ of the frequency equation
///            clamped: 1 + cos x cosh x = 0 (1.8751, 4.6941, …),
///            pinned:  tan x = tanh x (3.9266, 7.0686, …) and x = 0, the rigid rotation w ∝ x,
///          each giving s² + (d + β EI κ⁴) s + EI κ⁴ = 0: a pair while underdamped; two real roots
///          beyond, one toward −∞ and one toward the accumulation point −1/β. KnownEigenvalues
///          returns only eigenvalues right of −1/(2β), where the list is complete; the stable
///          part's abscissa is the largest of their real parts and −1/β. The pinned beam's
///          rotation gives 0 and −d: a Jordan block at d = 0, so |d| ≥ 1e-3 is required, and since
///          they are computed to about ε ‖A_h‖ / |d| (‖A_h‖ ∝ EI (1 + β) (N/ℓ)⁴), ℓ⁴ |d| / (EI (1 + β)) ≥ 0.02.
/// Modes    With Y the mode shape normalised by ∫₀ℓ Y² dx = 1, the modal equation is
///          a'' + (d + β EI κ⁴) a' + EI κ⁴ a = b u, b = Y(ℓ) (force) or Y'(ℓ) (moment), so the
///          residue of G at a root λ is b c / (2λ + d + β EI κ⁴) with c = Y(x₀) (× λ for the
///          velocity). An unstable mode is reported with Cφ = c and ⟨B, ψ⟩ = b / (2λ + d + β EI κ⁴)
///          (φ = (Y, λY), so Cφ = 0 only where the output cannot see the mode).
/// Discrete nodes x_j = jh, j = 1..N (w_0 = 0), states z = [w_1..w_N; v_1..v_N], v = w_t. EI m_xxxx
///          by the five-point stencil with ghosts from the end conditions (root: m_{−1} = m_1
///          clamped, −m_1 pinned; tip: central m_xx(ℓ) and m_xxx(ℓ)), the tip node a half cell:
///          the force enters as 2u/h on v_N, the moment as −u/h² on v_{N−1} and 2u/h² on v_N.
///          W = diag(h, …, h, h/2) makes W D4 symmetric; the Gram matrix is the energy inner
///          product blockdiag(EI W D4, W) (pinned: EI W D4 + W, since D4 has the rotation in its
///          kernel). The output interpolates quadratically through the three nodes nearest x₀ (exact
///          for the clamped root's w ≈ c x²). |G_h − G| = O(h²). G at a sensor within 1.5/|κ| of the
///          root is summed from W's derivatives there (no cancellation for tiny ξ₀).
#include <Eigen/Dense>

#include <vector>

#include "pdeode/pde/operator.h"
#include "pdeode/pde/parameters.h"

namespace pdeode::plugins::beam {

enum class Root { kClamped, kPinned };
enum class Load { kForce, kMoment };
enum class Output { kDisplacement, kVelocity };

/// The configuration of one beam; the defaults are the schema's.
struct BeamConfig {
  double length{1.0};
  double stiffness{1.0};     ///< EI
  double kelvin_voigt{0.01};  ///< β
  double damping{0.1};       ///< d
  Root root{Root::kClamped};
  Load load{Load::kForce};
  Output output{Output::kDisplacement};
  double sensor_position{1.0};  ///< ξ₀: the output at x₀ = ξ₀ ℓ
  static BeamConfig FromParameters(const ParameterSet& parameters);
};

const ParameterSchema& BeamSchema();

/// The j-th positive root κ_j ℓ (j ≥ 1) of the frequency equation of a beam free at ℓ.
double FrequencyRoot(Root root, int j);

class BeamModel final : public PdeModel {
 public:
  /// @throws InputError for a value outside the schema's ranges, or a pinned beam with |d| < 1e-3.
  explicit BeamModel(BeamConfig config);

  ModelInfo Info() const override;
  Eigen::MatrixXcd TransferFunction(Complex s) const override;
  std::vector<Complex> KnownEigenvalues(int count) const override;
  std::vector<UnstableMode> UnstableModes() const override { return unstable_; }
  DiscreteSystem Discretize(int resolution) const override;

  /// A mode shape Y normalised by ∫₀ℓ Y² dx = 1 (sign arbitrary), at the sensor and the tip.
  struct ModeShape {
    double at_sensor{0.0};
    double at_tip{0.0};
    double slope_at_tip{0.0};  ///< Y'(ℓ)
  };
  /// The shape of the mode κ ℓ = `kappa_l` (a root of the frequency equation; 0 for the pinned
  /// beam's rigid rotation).
  ModeShape Shape(double kappa_l) const;

  const BeamConfig& config() const { return config_; }

 private:
  void BuildSpectrum();

  BeamConfig config_;
  std::vector<Complex> known_;
  std::vector<UnstableMode> unstable_;
  double abscissa_{0.0};
};

}  // namespace pdeode::plugins::beam
