#pragma once
/// @file
/// The 1-D pieces the heat plate is separated into (docs/heat-plate.md):
///  - `ModeFamily`: the eigenfunctions of −d²/dτ² on (0, L) with a Neumann, Dirichlet or Robin
///    condition at each end, L²-normalised, with their segment integrals in closed form;
///  - `NormalProfile`: cosh/sinh functions of μ = √m, m complex, evaluated with their growth
///    e^{μξ} kept apart, so that ratios of them stay finite for the fast tangential modes.

#include <array>
#include <atomic>
#include <complex>
#include <memory>
#include <mutex>

namespace pdeode::plugins::heat_plate {

using Complex = std::complex<double>;

/// A boundary condition at one end of an interval or on one edge, in the outward normal n:
/// Neumann ∂z/∂n = 0, Dirichlet z = 0, Robin ∂z/∂n + β z = 0 (β > 0).
struct EdgeCondition {
  enum class Kind { kNeumann, kDirichlet, kRobin };
  Kind kind{Kind::kNeumann};
  double beta{0.0};  ///< Robin coefficient; 0 for Neumann
};

/// The eigenfunctions T_k of −T'' = κ_k² T on (0, L) with `low` at τ = 0 and `high` at τ = L,
/// in increasing κ_k ≥ 0, ‖T_k‖ = 1 in L²(0, L). Neumann–Neumann, Dirichlet–Dirichlet and the
/// mixed Neumann/Dirichlet pairs have κ_k in closed form (kπ/L, (k + ½)π/L); with a Robin end
/// κ_k is the one root of the end condition in the bracket the two closed-form neighbours give
/// (β = 0 is Neumann, β = ∞ Dirichlet, and κ_k grows with β), found by TOMS 748.
class ModeFamily {
 public:
  ModeFamily(double length, EdgeCondition low, EdgeCondition high);

  double length() const { return length_; }
  /// κ_k; modes are computed on demand and kept.
  double Wavenumber(int k) const;
  /// T_k(τ).
  double Value(int k, double tau) const;
  /// ∫_{from}^{to} T_k(τ) dτ.
  double Integral(int k, double from, double to) const;
  /// True for the constant mode of Neumann–Neumann (κ_0 = 0).
  bool IsConstant(int k) const { return Wavenumber(k) == 0.0; }

 private:
  /// T_k = p cos κτ + q sin κτ before normalisation.
  struct Mode {
    double kappa{0.0};
    double p{0.0};
    double q{0.0};
  };
  const Mode& Get(int k) const;
  void Grow(int k) const;  ///< computes the modes up to k
  Mode Compute(int k) const;
  double length_;
  EdgeCondition low_, high_;
  // The modes are computed on demand inside const calls, which the plugin interface lets
  // several threads make at once (docs/writing-a-plugin.md). They are kept in chunks that never
  // move, so a reader takes no lock: a mode is written before the count that publishes it is
  // stored (release), and a reader that loads the count (acquire) sees the mode. Growing is
  // serialised by `growing_`. Up to 2^20 modes; the series takes at most 2^16.
  static constexpr int kChunk = 4096, kChunks = 256;
  mutable std::array<std::unique_ptr<Mode[]>, kChunks> chunks_;
  mutable std::atomic<int> count_{0};
  mutable std::mutex growing_;
};

/// For m ∈ ℂ and ξ ≥ 0, with μ = √m (Re μ ≥ 0): C = cosh μξ, S = sinh(μξ)/μ and
/// Q = (cosh μξ − 1)/m, each entire in m, stored as e^{exponent} · mantissa with a common
/// exponent (μξ for |mξ²| ≥ 1, 0 below, where the power series is used).
struct NormalProfile {
  Complex exponent;
  Complex c, s, q;
  /// Q only `with_integral` (otherwise left 0 where |m ξ²| ≥ 1): only a side edge's output
  /// integrates the profile, and Q costs a third exponential and a division per series term.
  static NormalProfile At(Complex m, double xi, bool with_integral = true);
};

}  // namespace pdeode::plugins::heat_plate
