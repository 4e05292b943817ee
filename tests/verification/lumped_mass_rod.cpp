// Test plugin `lumped_mass_rod`: a heat rod z_t = z_xx on (0, ℓ) with a lumped thermal mass m at
// x = 0 (dynamic boundary condition m z_t(0) = z_x(0)), flux input z_x(ℓ) = u, output y = z(0).
// Built into its own folder (tests/verification) so `pdeode plugins` never sees it by default.
//
// Exact view. With w² = s, ẑ(x) = a (cosh wx + m s sinh(wx)/w) solves sẑ = ẑ'' and the mass
// condition; ẑ'(ℓ) = u gives
//     G(s) = 1 / D(s),   D(s) = w sinh(wℓ) + m s cosh(wℓ) = s (ℓ S + m C),
//     S = sinh(wℓ)/(wℓ), C = cosh(wℓ)   (functions of s only; m = 0: the Neumann rod),
//     D'(s) = (ℓ/2)(1 + m ℓ s) S + (ℓ/2 + m) C,   G'(s) = −D'/D².
// Eigenvalues (zeros of D): s = 0, and s = −μ² with sin(μℓ) + m μ cos(μℓ) = 0, i.e.
// tan(μℓ) = −m μ, one root μ_k in ((k − 1/2)π/ℓ, kπ/ℓ) for k = 1, 2, ...
// State space L²(0, ℓ) × R, ⟨(z, ζ), (v, η)⟩ = ∫ z v dx + m ζ η; A is self-adjoint there, the
// zero mode is φ = 1 (with ζ = z(0) = 1), ψ = φ / ‖φ‖² = 1/(ℓ + m), Cφ = 1, ⟨B, ψ⟩ = ψ(ℓ) =
// 1/(ℓ + m); res_{s=0} G = 1/D'(0) = 1/(ℓ + m).
//
// `wrong_coupling = true` reports the input coupling 1/ℓ instead (a plugin author's mistake:
// forgetting the mass). Nothing else changes: the verification tests check that the mistake
// shows in the closed loop, the conformance tests that plugin-check sees it (the residue).
//
// `reaction` r adds r z to both equations (A + rI): G_r(s) = G(s − r), every eigenvalue shifts by
// r, the eigenfunctions stay. r < 0 leaves no unstable mode; r must stay below μ_1², so that the
// shifted constant mode is the only one with Re ≥ 0.
//
// Built with LUMPED_MASS_ROD_DEFECT=<k> (tests/conformance), the plugin carries one deliberate
// defect of the kind plugin authors make, for the tests that plugin-check and the host catch it:
//   1 the mass doubled in G        2 the sign of r in G (invisible at the default r = 0)
//   3 an honest first-order scheme at the mass, (m + h) z_0' = (z_1 − z_0)/h, declared order 1 (no
//     defect: it must pass)        4 wrong eigenvalues (the roots for the mass m/2)
//   5 the stable abscissa doubled  6 B_h one row short         7 G(s) not finite
//   8 a non-symmetric Gram matrix  9 a profile input map one row short (ProfileMap::input_map)
//
// Discrete view at N: nodes x_i = i h, h = ℓ/N, i = 0..N, all states,
//     (m + h/2) z_0' = (z_1 − z_0)/h,   z_i' = (z_{i+1} − 2 z_i + z_{i−1})/h²,
//     (h/2) z_N' = u − (z_N − z_{N−1})/h,   y = z_0;
// Gram W = diag(m + h/2, h, ..., h, h/2) (trapezoid plus the mass), W A symmetric, A_h 1 = 0.
#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "pdeode/core/error.h"
#include "pdeode/plugin/abi.h"

#ifndef LUMPED_MASS_ROD_DEFECT
#define LUMPED_MASS_ROD_DEFECT 0
#endif

namespace {

constexpr int kDefect = LUMPED_MASS_ROD_DEFECT;

using pdeode::Complex;

// D(s) scaled by a factor f (G = f / D), evaluated so that it neither overflows nor cancels: a
// Taylor series in z = s ℓ² for |z| < 1 (f = 1), otherwise cosh, sinh written with
// E = exp(−wℓ), Re w ≥ 0, and f = 2E.
struct ScaledDenominator {
  Complex f, d;
};

ScaledDenominator Denominator(Complex s, double length, double mass) {
  const Complex z = s * length * length;
  ScaledDenominator out;
  if (std::abs(z) < 1.0) {
    // S = Σ z^k/(2k+1)!, C = Σ z^k/(2k)!
    Complex sum_s = 0.0, sum_c = 0.0, term = 1.0;  // term = z^k/(2k)!
    for (int k = 0; k < 30; ++k) {
      sum_c += term;
      sum_s += term / static_cast<double>(2 * k + 1);
      term *= z / static_cast<double>((2 * k + 1) * (2 * k + 2));
    }
    out.f = 1.0;
    out.d = s * (length * sum_s + mass * sum_c);
  } else {
    const Complex w = std::sqrt(s);  // principal: Re w ≥ 0
    const Complex e2 = std::exp(-2.0 * w * length);
    out.f = 2.0 * std::exp(-w * length);
    // e^{wℓ}/2 factored out: sinh → (1 − E²), cosh → (1 + E²)
    out.d = w * (1.0 - e2) + mass * s * (1.0 + e2);
  }
  return out;
}

// μ_k, the k-th positive root of sin(μℓ) + m μ cos(μℓ) = 0, by bisection on
// ((k − 1/2)π/ℓ, kπ/ℓ), where the function changes sign exactly once.
double Root(int k, double length, double mass) {
  const double pi = 3.14159265358979323846;
  auto f = [&](double mu) { return std::sin(mu * length) + mass * mu * std::cos(mu * length); };
  double lo = (k - 0.5) * pi / length, hi = k * pi / length;
  double f_lo = f(lo);
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double f_mid = f(mid);
    if ((f_mid < 0) == (f_lo < 0)) {
      lo = mid;
      f_lo = f_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

class LumpedMassRodModel final : public pdeode::PdeModel {
 public:
  LumpedMassRodModel(double length, double mass, double reaction, bool wrong_coupling)
      : length_(length), mass_(mass), reaction_(reaction), wrong_coupling_(wrong_coupling) {
    PDEODE_THROW_UNLESS(std::isfinite(length_) && length_ > 0.0,
                        "lumped_mass_rod: length must be positive and finite, got {}", length_);
    PDEODE_THROW_UNLESS(std::isfinite(mass_) && mass_ > 0.0,
                        "lumped_mass_rod: mass must be positive and finite, got {}", mass_);
    const double mu1 = Root(1, length_, mass_);
    PDEODE_THROW_UNLESS(reaction_ < mu1 * mu1,
                        "lumped_mass_rod: reaction {} would make a second mode unstable (it must "
                        "stay below mu_1^2 = {})", reaction_, mu1 * mu1);
  }

  pdeode::ModelInfo Info() const override {
    pdeode::ModelInfo info;
    info.roles = {pdeode::Role::kActuator};
    info.input_names = {"z_x(" + Number(length_) + ")"};
    info.output_names = {"z(0)"};
    info.stiffness = pdeode::StiffnessClass::kParabolic;
    info.default_resolution = 100;
    info.declared_order = kDefect == 3 ? 1.0 : 2.0;
    const double mu1 = Root(1, length_, mass_);
    // Without an unstable mode (r < 0) the shifted constant mode is the rightmost eigenvalue.
    info.stable_part_abscissa = reaction_ < 0.0 ? reaction_ : reaction_ - mu1 * mu1;
    if (kDefect == 5) info.stable_part_abscissa *= 2.0;  // declared twice too far left
    info.input_admissible = true;
    info.description = "heat rod z_t = z_xx on (0, " + Number(length_) + "), lumped mass m = " +
                       Number(mass_) + " at x = 0 (m z_t(0) = z_x(0)), z_x(" + Number(length_) +
                       ") = u, y = z(0)";
    return info;
  }

  Eigen::MatrixXcd TransferFunction(Complex s) const override {
    if (kDefect == 7) return Eigen::MatrixXcd::Constant(1, 1, Complex(std::nan(""), 0.0));
    const ScaledDenominator den = Denominator(Shifted(s), length_, kDefect == 1 ? 2.0 * mass_ : mass_);
    return Eigen::MatrixXcd::Constant(1, 1, den.f / den.d);
  }

  std::vector<Complex> KnownEigenvalues(int count) const override {
    std::vector<Complex> values;
    if (count <= 0) return values;
    values.emplace_back(reaction_, 0.0);
    for (int k = 1; static_cast<int>(values.size()) < count; ++k) {
      const double mu = Root(k, length_, kDefect == 4 ? 0.5 * mass_ : mass_);
      values.emplace_back(reaction_ - mu * mu, 0.0);
    }
    return values;
  }

  std::vector<pdeode::UnstableMode> UnstableModes() const override {
    if (reaction_ < 0.0) return {};
    pdeode::UnstableMode mode;
    mode.eigenvalue = reaction_;
    mode.output_coupling = Eigen::VectorXd::Constant(1, 1.0);  // C φ = φ(0) = 1
    // ⟨B, ψ⟩ = ψ(ℓ) = 1/(ℓ + m); the deliberate mistake forgets the mass (and, like a real
    // mistake, says nothing about it: the description stays the same).
    const double coupling = wrong_coupling_ ? 1.0 / length_ : 1.0 / (length_ + mass_);
    mode.input_coupling = Eigen::RowVectorXd::Constant(1, coupling);
    mode.description = "phi0 = 1, psi0 = 1/(l + m) (constant mode of rod and mass)";
    return {mode};
  }

  pdeode::DiscreteSystem Discretize(int resolution) const override {
    PDEODE_THROW_UNLESS(resolution >= 2, "lumped_mass_rod: resolution must be at least 2, got {}",
                        resolution);
    const int n_cells = resolution;
    const int n = n_cells + 1;
    const double h = length_ / n_cells;
    using Triplet = Eigen::Triplet<double>;
    std::vector<Triplet> a, gram, identity;
    const double w0 = kDefect == 3 ? mass_ + h : mass_ + 0.5 * h;  // 3: the O(h) mass node
    a.emplace_back(0, 0, -1.0 / (h * w0));
    a.emplace_back(0, 1, 1.0 / (h * w0));
    for (int i = 1; i < n_cells; ++i) {
      a.emplace_back(i, i - 1, 1.0 / (h * h));
      a.emplace_back(i, i, -2.0 / (h * h));
      a.emplace_back(i, i + 1, 1.0 / (h * h));
    }
    a.emplace_back(n_cells, n_cells - 1, 2.0 / (h * h));
    a.emplace_back(n_cells, n_cells, -2.0 / (h * h));
    for (int i = 0; i < n; ++i) {
      gram.emplace_back(i, i, i == 0 ? w0 : (i == n_cells ? 0.5 * h : h));
      identity.emplace_back(i, i, 1.0);
    }
    pdeode::DiscreteSystem system;
    for (int i = 0; i < n; ++i) a.emplace_back(i, i, reaction_);
    if (kDefect == 8) gram.emplace_back(0, 1, h);
    system.A.resize(n, n);
    system.A.setFromTriplets(a.begin(), a.end());
    system.B.resize(kDefect == 6 ? n - 1 : n, 1);
    system.B.insert(kDefect == 6 ? n_cells - 1 : n_cells, 0) = 2.0 / h;
    system.C.resize(1, n);
    system.C.insert(0, 0) = 1.0;
    system.D.resize(1, 1);
    system.nodes = Eigen::VectorXd::LinSpaced(n, 0.0, length_);
    system.gram.resize(n, n);
    system.gram.setFromTriplets(gram.begin(), gram.end());
    pdeode::ProfileMap profile;
    profile.name = "z";
    profile.map.resize(n, n);
    profile.map.setFromTriplets(identity.begin(), identity.end());
    if (kDefect == 9) profile.input_map.resize(n - 1, 1);  // every node is a state: none is needed
    system.profiles.push_back(profile);
    return system;
  }

 private:
  static std::string Number(double value) { return fmt::format("{:g}", value); }
  /// G_r(s) = G(s − r); defect 2 shifts the wrong way.
  Complex Shifted(Complex s) const { return kDefect == 2 ? s + reaction_ : s - reaction_; }

  double length_;
  double mass_;
  double reaction_;
  bool wrong_coupling_;
};

class LumpedMassRodPlugin final : public pdeode::PdePlugin {
 public:
  LumpedMassRodPlugin() {
    schema_.AddReal("length", 1.0, "m", "length l of the rod (0, l); z_x(l) = u is the input", pdeode::Range::Above(0.0));
    schema_.AddReal("mass", 0.5, "m", "lumped thermal mass m at x = 0: m z_t(0) = z_x(0)", pdeode::Range::Above(0.0));
    schema_.AddReal("reaction", 0.0, "1/s",
                    "r in z_t = z_xx + r z and m z_t(0) = z_x(0) + r m z(0) (below mu_1^2)");
    schema_.AddBoolean("wrong_coupling", false,
                       "test only: report the WRONG input coupling 1/l of the zero mode instead "
                       "of 1/(l + m)");
  }
  std::string Description() const override {
    return "test plugin: heat rod z_t = z_xx on (0, length) with a lumped thermal mass m at x = 0 "
           "(dynamic boundary condition m z_t(0) = z_x(0)), flux input z_x(length) = u, output "
           "y = z(0); G(s) = 1/(sqrt(s) sinh(sqrt(s) l) + m s cosh(sqrt(s) l)), one unstable mode "
           "lambda = 0 with input coupling 1/(l + m) (1/l with wrong_coupling, a deliberate "
           "mistake). Second-order finite differences on N+1 nodes, all states, Gram = "
           "trapezoid weights plus m at node 0.";
  }
  const pdeode::ParameterSchema& Schema() const override { return schema_; }
  std::unique_ptr<pdeode::PdeModel> CreateModel(const pdeode::ParameterSet& parameters,
                                                const pdeode::HostServices& /*services*/) const override {
    return std::make_unique<LumpedMassRodModel>(
        parameters.GetReal("length"), parameters.GetReal("mass"), parameters.GetReal("reaction"),
        parameters.GetBoolean("wrong_coupling"));
  }

 private:
  pdeode::ParameterSchema schema_;
};

}  // namespace

// PDEODE_PLUGIN_NAME is the CMake target name (pdeode_add_plugin): one source, several plugins.
PDEODE_REGISTER_PLUGIN(LumpedMassRodPlugin, PDEODE_PLUGIN_NAME, "1.0.0")
